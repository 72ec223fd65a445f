"""``pushcli validate`` and ``pushcli model``: configs checked, and the model asked about one push."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import Annotated, Any

import typer

from pushcli.cli.common import (
    PANEL_CONFIG,
    JsonOption,
    SetOption,
    app,
    emit_json,
    emit_json_lines,
    errors,
    overrides,
    recorded_warnings,
    say,
)
from pushcli.cli.render import answer_json, show_final, show_model


def _config_files(paths: list[Path]) -> Iterator[tuple[Path, str | None]]:
    """Yield each YAML file to check, or (path, problem) for a path that gives none."""
    for path in paths:
        if path.is_dir():
            found = sorted(p for p in path.rglob("*") if p.suffix.lower() in (".yaml", ".yml") and p.is_file())
            if not found:
                yield path, "no config files (*.yaml, *.yml) in this folder"
            for file in found:
                yield file, None
        elif path.is_file():
            yield path, None
        elif path.exists():
            yield path, "not a regular file"
        else:
            yield path, "no such file or folder"


@app.command(rich_help_panel=PANEL_CONFIG)
def validate(
    paths: Annotated[list[Path], typer.Argument(help="Config files or folders (searched for *.yaml, *.yml).")],
    set_: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Load and check configs; print [b]file:line:col: key.path: message[/b] for each problem.

    Values that are valid but implausible for a tabletop push (a size in cm, a mass in g, ...) get
    [b]file:line:col: warning: key.path: message[/b] with the unit expected; they keep exit 0.
    """
    with errors():
        changes = overrides(set_)
        results = [_validated(path, problem, changes) for path, problem in _config_files(paths)]
        bad = [r for r in results if not r["ok"]]
        for r in results:
            if r["ok"]:
                say(f"ok    {r['path']}  ({r['kind']}{' ' + r['name'] if r['name'] else ''})")
            for line in (*r["errors"], *r["warnings"]):
                say(line)
        warned = sum(len(r["warnings"]) for r in results)
        plural = "" if warned == 1 else "s"
        say(f"{len(results) - len(bad)} of {len(results)} config files valid, {warned} warning{plural}")
        if len(results) == 1 and paths[0].is_file():
            emit_json(results[0], json_out)
        else:
            aggregate = {"files": len(results), "valid": len(results) - len(bad), "warnings": warned}
            emit_json_lines(results, aggregate, json_out)
        if bad:
            raise typer.Exit(2)


def _validated(path: Path, problem: str | None, changes: list[Any]) -> dict[str, Any]:
    """One file's result: its kind and name, errors and warnings (the lines printed for them)."""
    import warnings

    from pushcli.config import load
    from pushcli.config.document import display_path
    from pushcli.errors import ConfigError

    shown = display_path(path)
    result: dict[str, Any] = {"command": "validate", "path": shown, "kind": None, "name": "", "ok": False}
    if problem is not None:
        return {**result, "errors": [f"{shown}: {problem}"], "warnings": []}

    def placed(lines: list[str]) -> list[str]:
        """An override's problem names the --set; say which file it was applied to."""
        return [f"{line} (in {shown})" if line.startswith("--set") else line for line in lines]

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            spec = load(path, changes)
        except ConfigError as exc:
            errors = placed([str(issue) for issue in exc.issues])
            return {**result, "errors": errors, "warnings": placed(recorded_warnings(caught))}
    kind = type(spec).__name__.removesuffix("Spec").lower()
    name = getattr(spec, "name", None) or ""
    found = placed(recorded_warnings(caught))
    return {**result, "kind": kind, "name": name, "ok": True, "errors": [], "warnings": found}


@app.command(rich_help_panel=PANEL_CONFIG)
def model(
    object_file: Annotated[Path, typer.Argument(metavar="OBJECT.yaml", help="Object config.")],
    contact: Annotated[
        tuple[float, float],
        typer.Option(
            metavar="CX CY", help="Where the finger touches, object frame (m); projected onto the closest face."
        ),
    ],
    push: Annotated[tuple[float, float], typer.Option(metavar="VX VY", help="Finger velocity, object frame (m/s).")],
    force: Annotated[
        tuple[float, float] | None,
        typer.Option(metavar="FX FY", help="Finger force on the object, object frame (N): does it start motion?"),
    ] = None,
    pose: Annotated[
        tuple[float, float, float],
        typer.Option(
            metavar="X Y THETA", help="Object pose in the table frame (m, m, rad), for the table-frame twist."
        ),
    ] = (0.0, 0.0, 0.0),
    belief: Annotated[
        Path | None,
        typer.Option(
            "--belief",
            metavar="FILE",
            help="An estimates file about the object (pushcli fit -o, explore): its values are the model's.",
        ),
    ] = None,
    travel: Annotated[
        float | None,
        typer.Option(
            "--travel",
            metavar="D",
            help="Also predict the final pose of a straight push at --push over D m of finger travel.",
        ),
    ] = None,
    spread: Annotated[
        int | None,
        typer.Option(
            "--spread",
            metavar="N",
            help="And draw N final poses from --belief's variation (a fit's; --travel default its pushes' mean).",
        ),
    ] = None,
    seed: Annotated[
        int | None, typer.Option("--seed", metavar="SEED", help="Seed of --spread's draws (default 0).")
    ] = None,
    set_: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Ask the model what a push does: f_max, m_max, the object twist, stick or slip, and start/stop.

    [b]--belief FILE[/b] answers with the file's values (a fit's finger friction and m_max factor).
    [b]--travel D[/b] also predicts where a straight push of the finger at [b]--push[/b] from the
    contact leaves the object after D m; [b]--spread N[/b] draws N final poses from the belief's
    variation: their median and 50 % / 90 % intervals (docs/spread.md).

    Example: [b]pushcli model configs/objects/icetea.yaml --contact -0.045 0.01 --push 0.02 0 --force 1.3 0[/b]
    """
    with errors():
        import numpy as np

        from pushcli.config import load_object
        from pushcli.errors import InputError
        from pushcli.model.query import query_push

        given = {"--contact": contact, "--push": push, "--pose": pose, "--force": force or ()}
        given["--travel"] = () if travel is None else (travel,)
        for option, values in given.items():
            if not all(math.isfinite(v) for v in values):
                raise InputError(f"{option}: expected finite numbers, got {' '.join(str(v) for v in values)}")
        if spread is not None and belief is None:
            raise InputError(f"--spread {spread}: give --belief FILE, a fit's estimates with a variation to draw from")
        if seed is not None and spread is None:
            raise InputError("--seed: it seeds --spread's draws; give --spread N")
        spec = load_object(object_file, overrides(set_))
        believed = None
        if belief is not None:
            from pushcli.runner.spread import belief_file

            believed = belief_file(spec, belief)
        obj = spec.nominal_model() if believed is None else believed.model(spec)
        try:
            with np.errstate(over="raise", invalid="raise", divide="raise"):
                answer = query_push(obj, contact, push, pose, force)
        except FloatingPointError:
            raise InputError("the numbers overflow in the model; give physical magnitudes (m, m/s, N)") from None
        limits = {
            "f_max_n": {"static": obj.f_max(), "kinetic": obj.f_max(kinetic=True)},
            "m_max_nm": {"static": obj.m_max(), "kinetic": obj.m_max(kinetic=True)},
            "m_max_over_f_max_m": obj.rho,
        }
        summary = {"command": "model", "object": spec.name, **limits, **answer_json(answer)}
        if belief is not None:
            summary["belief"] = str(belief)
        final = None
        if travel is not None or spread is not None:
            from pushcli.config.types import BeliefSpec
            from pushcli.runner.spread import straight_final

            rng = np.random.default_rng(0 if seed is None else seed)
            final = straight_final(spec, believed or BeliefSpec(), answer, travel, spread, rng)
            summary["final"] = final.to_json()
            if final.spread is not None:
                summary["predicted_final"] = final.spread.to_json()
        show_model(spec.name, limits, answer, to_stderr=json_out)
        if final is not None:
            show_final(final, to_stderr=json_out)
        emit_json(summary, json_out)


@app.command(rich_help_panel=PANEL_CONFIG)
def examples(
    folder: Annotated[Path, typer.Argument(metavar="DIR", help="Folder to write them into (created if need be).")],
    force: Annotated[bool, typer.Option("--force", help="Overwrite shipped files that exist in DIR.")] = False,
    json_out: JsonOption = False,
) -> None:
    """Write the shipped configs into DIR: objects/, robots/, trials/ and sweeps/, their references
    to each other intact (a trial's [b]object: ../objects/icetea.yaml[/b] works there).

    Refuses to replace a file that exists, unless [b]--force[/b].
    Example: [b]pushcli examples ex && pushcli push ex/trials/push-icetea.yaml -o push.mcap[/b]
    """
    with errors():
        import shlex

        from pushcli.config.examples import FOLDERS, write_examples

        written = write_examples(folder, force)
        here = shlex.quote(str(folder))
        trial = shlex.quote(str(folder / "trials" / "push-icetea.yaml"))
        upcoming = [f"pushcli validate {here}", f"pushcli push {trial} -o push.mcap"]
        for kind in FOLDERS:
            names = [name.split("/", 1)[1] for name in written.files if name.startswith(f"{kind}/")]
            say(f"{kind + '/':9}{', '.join(names)}")
        replaced = f", {len(written.overwritten)} of them replaced (--force)" if written.overwritten else ""
        say(f"wrote    {len(written.files)} files into {folder}{replaced}")
        say(f"next     {' && '.join(upcoming)}")
        summary = {
            "command": "examples",
            "folder": str(folder),
            "files": list(written.files),
            "overwritten": list(written.overwritten),
            "next": upcoming,
        }
        emit_json(summary, json_out)

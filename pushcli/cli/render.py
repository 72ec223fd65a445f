"""How the commands show their results to a person: lines and rich tables on stderr.

Each ``show_*`` takes what a command's run returned (its typed summary, :mod:`pushcli.summaries`; or the object a
log command read) and prints it; nothing here runs anything. ``--json`` output is the summary's ``to_json()``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pushcli.cli.common import say
from pushcli.cli.report_table import interval

if TYPE_CHECKING:
    from pushcli.analysis.metrics import PredictMetrics, PushMetrics, SimulateMetrics
    from pushcli.analysis.spread import FinalSpread
    from pushcli.config.types import ObjectSpec
    from pushcli.log.reader import LogInfo
    from pushcli.model.params import Estimate
    from pushcli.model.query import PushAnswer
    from pushcli.runner.offline import Analysis
    from pushcli.runner.spread import StraightFinal
    from pushcli.summaries import (
        ExploreSummary,
        FitSummary,
        ImportSummary,
        PredictSummary,
        PushSummary,
        Refused,
        ReplaySummary,
        ReplayTotals,
        SimulateSummary,
        SweepSummary,
    )

#: An exploration's parameters: summary key -> (label, unit).
PARAMETER_LABELS = {
    "mass": ("mass", "kg"),
    "table_static": ("table mu static", ""),
    "table_kinetic": ("table mu kinetic", ""),
    "finger_static": ("finger mu static", ""),
    "finger_kinetic": ("finger mu kinetic", ""),
}
#: A fit's parameters: summary key -> (label, unit).
FIT_LABELS = {
    "m_max_scale": ("m_max / f_max factor", ""),
    "finger_static": ("finger mu", ""),
    "cof_x": ("centre of friction x", "m"),
    "cof_y": ("centre of friction y", "m"),
    "finger_radius": ("probe radius", "m"),
}


def fmt(values: tuple[float, ...] | list[float], digits: int = 5) -> str:
    """Numbers as ``(a, b, ...)`` with ``digits`` significant digits (no ``-0``)."""
    return "(" + ", ".join(f"{v + 0.0:.{digits}g}" for v in values) + ")"


def show_prediction(metrics: PredictMetrics) -> None:
    """The prediction's errors beside the raw camera's (``predict``, ``replay``), "-" where missing."""

    def mm(value: float | None) -> str:
        return "-" if value is None else f"{1000 * value:.2f} mm"

    def deg(value: float | None) -> str:
        return "-" if value is None else f"{math.degrees(value):.2f} deg"

    m = metrics
    rmse, worst, final = mm(m.position_rmse_m), mm(m.position_max_m), mm(m.final_position_error_m)
    say(f"prediction position RMSE {rmse}, max {worst}, final {final}")
    rmse, worst, final = deg(m.angle_rmse_rad), deg(m.angle_max_rad), deg(m.final_angle_error_rad)
    say(f"           angle RMSE {rmse}, max {worst}, final {final}")
    camera = f"camera     position RMSE {mm(m.camera_position_rmse_m)}, angle RMSE {deg(m.camera_angle_rmse_rad)}"
    ratios = [
        mine / its
        for mine, its in ((m.position_rmse_m, m.camera_position_rmse_m), (m.angle_rmse_rad, m.camera_angle_rmse_rad))
        if mine is not None and its  # a camera without error (the truth thinned) has no ratio
    ]
    if len(ratios) == 2:
        camera += f"; the prediction's are {ratios[0]:.2f}x and {ratios[1]:.2f}x these"
    say(camera)


def answer_json(answer: PushAnswer) -> dict[str, Any]:
    """``pushcli model --json``: the model's answer as plain data (docs/summaries.md#model)."""
    out: dict[str, Any] = {
        "contact": {
            "given": list(answer.given_contact),
            "point": list(answer.contact),
            "face": answer.face,
            "normal": list(answer.normal),
            "distance_m": answer.distance,
        },
        "v_finger": list(answer.v_finger),
        "contact_state": answer.state.name.lower(),
        "v_contact": list(answer.v_contact),
        "slip_velocity": list(answer.v_slide),
        "twist_object": list(answer.twist),
        "pose": list(answer.pose),
        "twist_table": list(answer.twist_table),
    }
    if answer.force is not None:
        out["force"] = {
            "F_C": list(answer.force.F_C),
            "ratio_static": answer.force.ratio_static,
            "ratio_kinetic": answer.force.ratio_kinetic,
            "starts_motion": answer.force.starts_motion,
            "sustains_motion": answer.force.sustains_motion,
            "inside_friction_cone": answer.force.inside_friction_cone,
        }
    return out


def show_model(name: str, limits: dict[str, Any], answer: PushAnswer, to_stderr: bool) -> None:
    """``pushcli model``: the model's answer as a table, each row with its equation."""
    from rich.console import Console
    from rich.table import Table

    console = Console(stderr=to_stderr, highlight=False)
    table = Table(title=f"what the model says for {name}", title_justify="left", box=None, pad_edge=False)
    for header, style in (("", "bold"), ("", None), ("eq.", "dim")):
        table.add_column(header, style=style)
    f, m = limits["f_max_n"], limits["m_max_nm"]
    table.add_row("f_max (N)", f"static {f['static']:.5g}, kinetic {f['kinetic']:.5g}", "2b")
    table.add_row("m_max (N m)", f"static {m['static']:.5g}, kinetic {m['kinetic']:.5g}", "2a*")
    table.add_row("m_max / f_max (m)", f"{limits['m_max_over_f_max_m']:.6g}", "")
    table.add_row("contact (m)", f"{fmt(answer.contact)}, face {answer.face}, normal {fmt(answer.normal, 3)}", "")
    if abs(answer.distance) > 1e-9:
        side = "outside" if answer.distance > 0 else "inside"
        where = f"projected from {fmt(answer.given_contact)}, {abs(answer.distance) * 1000:.3g} mm {side}"
        table.add_row("", where, "")
    state = answer.state.name.lower().replace("_", "-")
    if state == "separate":
        state = "no push: the finger does not move into the face"
    table.add_row("finger (m/s)", f"{fmt(answer.v_finger)} -> [b]{state}[/b]", "19")
    table.add_row("contact point (m/s)", fmt(answer.v_contact), "")
    table.add_row("slip (m/s)", fmt(answer.v_slide), "20")
    table.add_row("twist, object frame", f"{fmt(answer.twist)} m/s, m/s, rad/s", "16")
    table.add_row("twist, table frame", f"{fmt(answer.twist_table)} at pose {fmt(answer.pose, 4)}", "17")
    if answer.force is not None:
        fa = answer.force
        cone = "inside" if fa.inside_friction_cone else "outside"
        table.add_row("force (N)", f"{fmt(fa.F_C)}, {cone} the finger friction cone", "18")
        if fa.inside_friction_cone:
            start = "starts to slide" if fa.starts_motion else "stays put"
            keep = "keeps sliding" if fa.sustains_motion else "stops"
            table.add_row("at rest", f"ratio {fa.ratio_static:.4g} (static): {start}", "8")
            table.add_row("sliding", f"ratio {fa.ratio_kinetic:.4g} (kinetic): {keep}", "8")
        else:
            table.add_row("", "a point finger cannot apply this force here (it would pull or slip)", "")
    console.print(table)
    console.print("[dim]* eq. 2a with the corrected denominator 12 l1 l2 (docs/model.md#eq-2a)[/dim]")


def show_final(final: StraightFinal, to_stderr: bool) -> None:
    """``model --travel``: the point prediction's final pose; with ``--spread`` the drawn ones'
    (on stdout with the model's table, unless ``--json`` puts both on stderr)."""
    x, y, theta = final.point
    lines = [
        f"pushed     {1000 * final.travel:.1f} mm in {final.duration:.2f} s ({final.rate:g} Hz fingertip samples): "
        f"final pose {1000 * x:.1f} mm, {1000 * y:.1f} mm, {math.degrees(theta):.2f} deg (table frame)"
    ]
    if final.spread is not None:
        lines += spread_lines(final.spread)
    print("\n".join(lines), file=sys.stderr if to_stderr else sys.stdout)


def show_simulate(summary: SimulateSummary) -> None:
    """``pushcli simulate``: where the log is, how fast it ran, what the object did."""
    sim, wall = summary.sim_time_s, summary.wall_time_s
    factor = sim / max(wall, 1e-9)
    say(f"log      {summary.log}")
    say(f"ran      {sim:.2f} s simulated in {wall:.2f} s ({factor:.0f}x real time)")
    say(f"stopped  {summary.stop_reason}")
    say(f"object   {_travel(summary.metrics)}")


def _travel(metrics: SimulateMetrics) -> str:
    """A simulation's object motion and largest finger force (``simulate``, ``analyze``)."""
    travel, turn = metrics.object_travel_m * 1000, math.degrees(metrics.object_rotation_rad)
    return f"moved {travel:.1f} mm, turned {turn:.1f} deg; largest finger force {metrics.max_finger_force_n:.3f} N"


def show_predict(summary: PredictSummary) -> None:
    """``pushcli predict``: the log, the run, the prediction's errors."""
    sim, wall = summary.sim_time_s, summary.wall_time_s
    say(f"log        {summary.log}")
    say(f"ran        {sim:.2f} s simulated in {wall:.2f} s; predictor {summary.predictor}")
    show_prediction(summary.metrics)
    for warning in summary.warnings:
        say(f"warning    {warning}")
    if summary.predicted_final is not None:
        show_spread(summary.predicted_final)


def show_push(summary: PushSummary) -> None:
    """``pushcli push``: the log, the run, the program's account, where the object ended, the push."""
    sim, wall = summary.sim_time_s, summary.wall_time_s
    say(f"log        {summary.log}")
    say(f"ran        {sim:.2f} s simulated in {wall:.2f} s ({sim / max(wall, 1e-9):.0f}x real time)")
    ended = "; ".join(summary.pushes) if summary.pushes else "none ended"  # cut short in the middle of one
    say(f"program    {summary.stop_reason}; {summary.approaches} approach(es): {ended}")
    _push_outcome(summary.metrics, summary.success)


def _push_outcome(m: PushMetrics, success: bool | None) -> None:
    """Where a push left the object, whether that is a success, and the push's path (``push``, ``analyze``)."""
    if m.final_position_error_m is not None and m.final_angle_error_rad is not None:
        verdict = "success" if success else "missed (1 cm, 5 deg)"
        say(
            f"final      {1000 * m.final_position_error_m:.1f} mm, "
            f"{math.degrees(m.final_angle_error_rad):.2f} deg from the goal (truth): {verdict}"
        )
    to_goal = m.time_to_goal_s
    say(
        f"push       path {1000 * (m.path_length_m or 0.0):.0f} mm, time to goal "
        + ("-" if to_goal is None else f"{to_goal:.1f} s")
        + f", slip at most {1000 * (m.max_slip_m or 0.0):.1f} mm, {m.contact_losses} contact loss(es)"
    )


def show_sweep(summary: SweepSummary) -> None:
    """``pushcli sweep``: trials done and failed, success rate and metric quantiles with intervals."""
    s = summary
    agg = s.aggregates
    say(
        f"sweep      {s.folder}: {s.trials} trials, {s.completed} done, "
        f"{s.failed} failed" + (f", {s.pending} not run" if s.pending else "")
    )
    say(f"results    {s.results}")
    if agg.rated and agg.success_rate is not None:
        lo, hi = agg.success_interval
        percent = interval(100 * lo, 100 * hi, lambda v: f"{v:.1f}")
        say(f"success    {agg.successes} of {agg.rated} ({100 * agg.success_rate:.1f} %; 95 % interval {percent} %)")
    from pushcli.analysis.sweeps import metric_scale

    for name, q in agg.metrics.items():
        scale, unit = metric_scale(name)

        def text(value: float, scale: float = scale) -> str:
            return f"{scale * value + 0.0:.2f}"

        unit = f" {unit}" if unit else ""
        lo, hi = q.median_interval
        median, p90 = text(q.median) + unit, text(q.p90) + unit
        say(f"{name}  median {median} (95 % interval {interval(lo, hi, text)}{unit}), 90th percentile {p90}")
    say(f"ran        {s.wall_time_s:.1f} s, {s.sim_time_s:.0f} s simulated in all")


def show_replay(summary: ReplaySummary) -> None:
    """``pushcli replay``: the new log, the predictor run on it, its errors."""
    say(f"log        {summary.log} (from {summary.source}; {summary.camera_poses} camera poses)")
    _show_predictor(summary)
    show_prediction(summary.metrics)
    if summary.predicted_final is not None:
        show_spread(summary.predicted_final)


def show_spread(spread: FinalSpread) -> None:
    """``replay`` and ``predict --spread``: :func:`spread_lines`."""
    for line in spread_lines(spread):
        say(line)


def spread_lines(spread: FinalSpread) -> list[str]:
    """The drawn final pose's median, 50 % and 90 % intervals (mm, deg), and where there is one,
    which 90 % intervals hold the recorded final pose."""
    q = spread.quantiles
    parts = []
    for c, scale, unit in (("x", 1000.0, "mm"), ("y", 1000.0, "mm"), ("theta", math.degrees(1.0), "deg")):
        v = {k: scale * q[c][k] for k in q[c]}
        parts.append(f"{c} {v['q50']:.1f} {unit} [{v['q25']:.1f}, {v['q75']:.1f}] [{v['q05']:.1f}, {v['q95']:.1f}]")
    lines = [f"final      {spread.draws} draws: median [50 %] [90 %] " + "; ".join(parts)]
    if spread.covered is not None:
        inside = [c for c in spread.covered if spread.covered[c]["90"]]
        lines.append(f"recorded   final pose inside the 90 % interval in {', '.join(inside) or 'none'} of x, y, theta")
    return lines


def _show_predictor(summary: ReplaySummary) -> None:
    loop = ", open loop (the first camera pose only)" if summary.open_loop else ""
    say(f"predictor  {summary.predictor}, contact from {summary.contact}{loop}")


def show_replays(results: list[ReplaySummary | Refused], totals: ReplayTotals) -> None:
    """``pushcli replay`` of many logs: a row per replayed log, then each metric's median and 90th
    percentile over them (m as mm, rad as deg); then how many were replayed."""
    from rich.console import Console
    from rich.table import Table

    from pushcli.analysis.sweeps import metric_label, metric_scale
    from pushcli.summaries import ReplaySummary

    def cell(name: str, value: float | None) -> str:
        return "-" if value is None or not math.isfinite(value) else f"{metric_scale(name)[0] * value:.2f}"

    # The table's columns are the metrics by name, as the aggregate has them.
    names = list(totals.metrics)
    table = Table(title=f"replay of {totals.logs} logs", title_justify="left")
    table.add_column("log", justify="left")
    for name in names:
        table.add_column(metric_label(name).replace(" (", "\n("), justify="right")
    done = [r for r in results if isinstance(r, ReplaySummary)]
    for r in done:
        values = r.metrics.as_dict()
        table.add_row(Path(r.source).name.removesuffix(".mcap"), *(cell(n, values.get(n)) for n in names))
    table.add_section()
    for label, key in (("median", "median"), ("90th percentile", "p90")):
        table.add_row(label, *(cell(name, totals.metrics[name][key]) for name in names))
    console = Console(stderr=True)
    if not console.is_terminal:
        console.width = max(console.width, 240)  # a log file keeps the whole table
    console.print(table)
    if done:
        _show_predictor(done[0])
    say(f"replayed   {totals.replayed} of {totals.logs} logs, {totals.refused} refused")


def show_import(summary: ImportSummary | Refused) -> None:
    """One line per imported push: its name, force convention, repairs, outline fit and log."""
    from pushcli.summaries import Refused

    if isinstance(summary, Refused):
        say(f"refused  {summary.error}")
        return
    name = Path(summary.source).name
    in_time = ("_out_of_order", "_duplicates")
    order = sum(n for key, n in summary.repairs.items() if key.endswith(in_time))
    glitches = {key: n for key, n in summary.repairs.items() if n and not key.endswith(in_time)}
    # Without implausible samples the line reads as it always has.
    why = f"{order} out of order or repeated, " + ", ".join(f"{key} {n}" for key, n in glitches.items())
    why = why + " implausible" if glitches else "out of order or repeated"
    outline = summary.outline
    median = outline.median_distance_m
    distance = "-" if median is None else f"{1000 * median:.1f} mm"
    say(
        f"ok       {name}: force {summary.force}, {order + sum(glitches.values())} samples dropped "
        f"({why}), "
        f"probe {distance} from the outline (deepest {1000 * outline.deepest_depth_m:+.1f} mm) -> {summary.log}"
    )
    for note in summary.notes:
        say(f"         note: {note}")


def _estimate(found: Estimate, unit: str) -> str:
    """``value +- std unit``."""
    return f"{found.value:.4g} +- {found.std:.2g} {unit}".strip()


def show_explore(summary: ExploreSummary, object_name: str) -> None:
    """``pushcli explore``: the run, each estimate beside the simulator's truth, what was written."""
    from rich.console import Console
    from rich.table import Table

    sim, wall = summary.sim_time_s, summary.wall_time_s
    say(f"log      {summary.log}")
    say(f"ran      {sim:.2f} s simulated in {wall:.2f} s; {summary.repetitions} repetitions")
    table = Table(
        title=f"{object_name}: estimates (value +- standard error), the repetitions' spread, and the simulator's truth"
    )
    for column in ("parameter", "estimate", "spread", "n", "truth", "error"):
        table.add_column(column, justify="left" if column == "parameter" else "right")
    for name, (label, unit) in PARAMETER_LABELS.items():
        truth = summary.truth[name]
        found = summary.estimates.get(name)
        if found is None:
            table.add_row(label, "[red]not measured[/red]", "", "0", f"{truth:.4g} {unit}".strip(), "")
            continue
        error = 100.0 * (found.value / truth - 1.0) if truth else math.nan
        table.add_row(
            label,
            _estimate(found, unit),
            "" if found.spread is None else f"{found.spread:.2g}",
            str(found.n),
            f"{truth:.4g} {unit}".strip(),
            f"{error:+.1f} %",
        )
    Console(stderr=True).print(table)
    moved = summary.object_moved_max_m
    if moved is not None:
        say(f"object   moved at most {1000 * moved:.1f} mm during the finger slides (camera; its noise included)")
    for again in summary.retried:
        say(f"again    repetition {again.repetition}, {again.action}: {again.reason}")
    for warning in summary.warnings:
        say(f"warning  {warning}")
    if summary.estimates_file is not None:
        say(f"wrote    {summary.estimates_file} (a trial's belief: may point here)")


def show_fit(summary: FitSummary, obj: ObjectSpec) -> None:
    """``pushcli fit``: the pushes, each fitted value beside the object config's, the errors before and after."""
    from rich.console import Console
    from rich.table import Table

    recorded, took = summary.sim_time_s, summary.wall_time_s
    say(f"pushes     {summary.pushes} ({recorded:.1f} s recorded), fit in {took:.1f} s")
    table = Table(title=f"{obj.name}: fitted to {summary.pushes} pushes (value +- std)")
    for column in ("parameter", "value", "n", "object config"):
        table.add_column(column, justify="left" if column == "parameter" else "right")
    nominal = {"m_max_scale": "1", "finger_static": f"{obj.finger.static:.4g}", "cof_x": "0", "cof_y": "0"}
    for key, (label, unit) in FIT_LABELS.items():
        found = summary.estimates.get(key)
        if found is not None:
            table.add_row(label, _estimate(found, unit), str(found.n), nominal.get(key, "-"))
    Console(stderr=True).print(table)
    for label, q in (("nominal", summary.final_error.nominal), ("fitted", summary.final_error.fit)):
        say(
            f"{label:<10} open-loop final error median {1000 * q.position_median_m:.2f} mm, "
            f"{math.degrees(q.angle_median_rad):.2f} deg; 90th percentile {1000 * q.position_p90_m:.2f} mm, "
            f"{math.degrees(q.angle_p90_rad):.2f} deg (on the fitted pushes)"
        )
    if summary.variation is not None:
        v = summary.variation.variation
        say(
            f"variation  finger mu lognormal over pushes: median {v.finger_mu_median:.3g}, log-std "
            f"{v.finger_mu_sigma_log:.2f}; own error {1000 * v.position_std:.2f} mm, "
            f"{math.degrees(v.angle_std):.2f} deg per {1000 * v.travel:.0f} mm of travel"
        )


def show_info(log: Path, found: LogInfo) -> None:
    """``pushcli info``: who wrote the log, its duration, each topic's count and rate, the config."""
    meta = found.metadata
    if found.finished:
        say(f"log       {log}")
    else:
        say(f"log       {log}  (not finished: salvaged {sum(found.counts.values())} messages; {found.problem})")
    say(f"written   by pushcli {meta.get('version', '?')}: {meta.get('command', '?')}, seed {meta.get('seed', '?')}")
    say(f"duration  {found.duration:.3f} s")
    for topic, count in sorted(found.counts.items()):
        rate = f"{(count - 1) / found.duration:8.1f} Hz" if found.duration > 0 and count > 1 else ""
        say(f"  {topic:22s} {count:8d}  {rate}")
    say("config:")
    for line in meta.get("config", "").splitlines():
        say(f"  {line}")


def show_analysis(log: Path, found: Analysis) -> None:
    """``pushcli analyze``: the metrics (or an exploration's estimates) recomputed from the log, in the
    words and units of the run's own output (mm, deg, s; a push's success, a prediction beside the camera)."""
    if not found.data.complete:
        say(f"warning: {log}: {found.data.problem}; analysed what could be read")
    seed = found.data.metadata.get("seed", "?")
    say(f"log        {log} ({found.command}, seed {seed}): recomputed from the log")
    from pushcli.analysis.metrics import PredictMetrics, PushMetrics, SimulateMetrics

    m = found.metrics
    if isinstance(m, PushMetrics):
        _push_outcome(m, found.success)
    elif isinstance(m, PredictMetrics):
        show_prediction(m)
        drawn = (found.data.summary() or {}).get("predicted_final")
        if isinstance(drawn, dict):  # a spread replay's draws: as its summary recorded them
            from pushcli.analysis.spread import FinalSpread

            show_spread(FinalSpread.from_json(drawn))
    elif isinstance(m, SimulateMetrics):
        say(f"object     {_travel(m)}")
    else:  # an exploration's estimates
        for name, (label, unit) in PARAMETER_LABELS.items():
            value = m.get(name)
            text = "not measured" if value is None else _estimate(value, unit)
            say(f"  {label:18s} {text}" + ("" if value is None else f" (n = {value.n})"))
    for warning in found.warnings:
        say(f"warning    {warning}")

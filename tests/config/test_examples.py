"""The shipped configs as package data: ``pushcli/examples`` is configs/ (one copy in git), the wheel's
package data holds exactly configs/'s files, and ``pushcli examples DIR`` writes them out, their
references intact, refusing to overwrite without ``--force``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config.examples import FOLDERS, shipped

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
PACKAGE = ROOT / "pushcli"
runner = CliRunner()


def config_files() -> set[str]:
    """Every file below configs/, as ``kind/name``."""
    return {p.relative_to(CONFIGS).as_posix() for p in CONFIGS.rglob("*") if p.is_file()}


def test_the_package_examples_are_configs() -> None:
    """One copy: pushcli/examples is a link to configs/, not a second set of files."""
    assert (PACKAGE / "examples").is_symlink()
    assert (PACKAGE / "examples").resolve() == CONFIGS.resolve()


def test_package_data_holds_exactly_the_files_of_configs() -> None:
    """pyproject.toml's package data, expanded as setuptools does (globs below the package), names
    every file of configs/ and nothing else: a file added to configs/ that the wheel would not carry
    fails here."""
    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["pushcli"]
    shipped_files = {
        p.relative_to(PACKAGE / "examples").as_posix()
        for pattern in patterns
        if pattern.startswith("examples/")
        for p in PACKAGE.glob(pattern)
        if p.is_file()
    }
    assert shipped_files == config_files()
    assert {name.split("/")[0] for name in shipped_files} == set(FOLDERS)


def test_the_installed_examples_are_the_configs() -> None:
    found = shipped()
    assert set(found) == config_files()
    assert all(found[name].read_bytes() == (CONFIGS / name).read_bytes() for name in found)


def invoke(*args: str | Path) -> tuple[int, str, str]:
    result = runner.invoke(app, [str(a) for a in args])
    return result.exit_code, result.stdout, result.stderr


def test_examples_writes_the_shipped_configs(tmp_path: Path) -> None:
    folder = tmp_path / "ex"
    code, out, err = invoke("examples", folder, "--json")
    assert code == 0, err
    summary = json.loads(out)
    assert summary["command"] == "examples" and summary["folder"] == str(folder)
    assert set(summary["files"]) == config_files() and summary["overwritten"] == []
    written = {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}
    assert written == config_files()
    assert all((folder / name).read_bytes() == (CONFIGS / name).read_bytes() for name in written)
    trial = folder / "trials" / "push-icetea.yaml"
    assert f"pushcli push {trial} -o push.mcap" in summary["next"]
    assert f"wrote    {len(written)} files into {folder}" in err and "next     pushcli validate" in err


def test_a_written_trial_validates_and_runs(tmp_path: Path) -> None:
    """The references between the written files hold there (the trials' ../objects, ../robots and the
    sweeps' ../trials): the whole folder validates, and a trial runs in a short mode."""
    folder = tmp_path / "ex"
    assert invoke("examples", folder)[0] == 0
    code, _, err = invoke("validate", folder)
    assert code == 0, err
    configs = len([name for name in config_files() if name.endswith(".yaml")])  # the plug-ins' .py are not configs
    assert f"{configs} of {configs} config files valid" in err
    log = tmp_path / "push.mcap"
    short = ["--set", "time_limit=1.0"]  # 1 s of simulated time: the approach's start
    code, out, err = invoke("push", folder / "trials" / "push-icetea.yaml", *short, "-o", log, "--json")
    assert code == 0, err
    assert json.loads(out)["trial"] == "push-icetea" and log.exists()


def test_a_written_plugin_trial_finds_its_module_beside_it(tmp_path: Path) -> None:
    """The example law is copied beside its trial and found there by a fresh interpreter started
    elsewhere (docs/plugins.md#where-a-module-is-found), not from this checkout."""
    folder = tmp_path / "ex"
    assert invoke("examples", folder)[0] == 0
    assert (folder / "trials" / "proportional_law.py").is_file()
    trial = folder / "trials" / "push-proportional.yaml"
    code = (
        "import sys; from pushcli.config import load_trial; from pushcli.runner.stacks import pusher_for; "
        f"law = pusher_for(load_trial({str(trial)!r})).law; "
        "print(type(law).__name__, sys.modules[type(law).__module__].__file__)"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True).stdout
    assert out.split() == ["ProportionalLaw", str(folder / "trials" / "proportional_law.py")]


def test_examples_refuses_to_overwrite_without_force(tmp_path: Path) -> None:
    folder = tmp_path / "ex"
    assert invoke("examples", folder)[0] == 0
    mine = folder / "objects" / "icetea.yaml"
    mine.write_text("# my own\n")
    first = folder / sorted(config_files())[0]
    code, out, err = invoke("examples", folder)
    assert code == 2 and out == ""
    more = len(config_files()) - 1
    assert err.splitlines() == [
        f"{first}: exists (and {more} more of the shipped files); --force overwrites the shipped files"
    ]
    assert mine.read_text() == "# my own\n"  # nothing was written
    code, out, err = invoke("examples", folder, "--force", "--json")
    assert code == 0, err
    assert set(json.loads(out)["overwritten"]) == config_files()
    assert mine.read_bytes() == (CONFIGS / "objects" / "icetea.yaml").read_bytes()
    # One file in the way is named alone; a file given as DIR is refused.
    (folder / "robots" / "rosie.yaml").unlink()
    for name in config_files() - {"robots/rosie.yaml", "objects/icetea.yaml"}:
        (folder / name).unlink()
    code, _, err = invoke("examples", folder)
    assert code == 2 and err.strip() == f"{mine}: exists; --force overwrites the shipped files"
    code, _, err = invoke("examples", mine)
    assert code == 2 and err.strip() == f"{mine}: is a file; give a folder for the examples"
    assert "Traceback" not in err


@pytest.mark.slow
def test_a_wheel_carries_the_examples_and_runs_them(tmp_path: Path) -> None:
    """From a real wheel in a fresh virtualenv (README, From a wheel): the wheel holds configs/'s
    files under pushcli/examples/; in an empty folder, examples, validate, push and model run."""
    env = {**os.environ, "PIP_CONSTRAINT": str(ROOT / "constraints.txt")}
    wheels = tmp_path / "whl"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(ROOT), "-w", str(wheels), "--no-deps", "-q"], env=env, check=True
    )
    (wheel,) = wheels.glob("pushcli-*.whl")
    with zipfile.ZipFile(wheel) as zf:
        names = {n.removeprefix("pushcli/examples/") for n in zf.namelist() if n.startswith("pushcli/examples/")}
    assert names == config_files()
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    subprocess.run([str(venv / "bin" / "pip"), "install", "-q", str(wheel)], env=env, check=True)
    work = tmp_path / "empty"
    work.mkdir()
    pushcli = str(venv / "bin" / "pushcli")
    for args in (
        ["examples", "ex"],
        ["validate", "ex"],
        ["push", "ex/trials/push-icetea.yaml", "-o", "p.mcap"],
        ["model", "ex/objects/icetea.yaml", "--contact", "-0.045", "0.01", "--push", "0.02", "0"],
    ):
        done = subprocess.run([pushcli, *args], cwd=work, capture_output=True, text=True)
        assert done.returncode == 0, (args, done.stderr)
    assert (work / "p.mcap").exists()

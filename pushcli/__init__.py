"""pushcli: effect-aware robot pushing after Ruiz-Ugalde, Cheng and Beetz, "Fast Adaptation for
Effect-aware Pushing" (IEEE-RAS Humanoids 2011).

The Python API (docs/api.md)::

    import pushcli

    trial = pushcli.load_trial("trials/push-icetea.yaml", overrides={"goal": [0.6, 0.1, 0.3]})
    result = pushcli.run(trial, seed=0, log="out.mcap")  # .success, .metrics.<name>, .summary, .log
    run = pushcli.read_log("out.mcap")  # .config, .summary, .topics, .stream(topic)

Its names are imported on first use, so that ``import pushcli`` (and the command line) stays light.
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

#: The public names and the modules that define them.
_API = {
    "load_trial": "pushcli.api",
    "run": "pushcli.api",
    "read_log": "pushcli.api",
    "fit": "pushcli.api",
    "import_mcube": "pushcli.api",
    "Result": "pushcli.api",
    "Run": "pushcli.api",
    "FitResult": "pushcli.api",
    "check_stack": "pushcli.runner.contract",
    "check_predictor": "pushcli.runner.contract",
    "check_law": "pushcli.runner.contract",
    "StackContractError": "pushcli.runner.contract",
    "RobotStack": "pushcli.robot.base",
    "RobotSetup": "pushcli.robot.base",
    "Predictor": "pushcli.robot.base",
    "PushLaw": "pushcli.robot.control.law",
}

__all__ = ["__version__", *sorted(_API)]


def __getattr__(name: str) -> Any:
    if name in _API:
        import importlib

        value = getattr(importlib.import_module(_API[name]), name)
        globals()[name] = value  # once imported, a plain attribute
        return value
    raise AttributeError(f"module 'pushcli' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)

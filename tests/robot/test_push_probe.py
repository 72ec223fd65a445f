"""The pushing probe in the simulator: touch, load, slide; the estimators read table friction from it.

The mass is taken as known here (its own estimate is another action): this checks the probe,
the estimators and the simulator's friction together, against the configured truth.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pushcli.config import load_trial, parse_override
from pushcli.log.writer import LogWriter
from pushcli.model.limit_surface import GRAVITY
from pushcli.robot.explore.estimators import breakaway_and_sliding
from pushcli.robot.explore.push_probe import PushProbe
from pushcli.runner.trial import TrialLoop

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


@pytest.mark.parametrize("name", ["icetea", "cereal", "mcube-hex"])
def test_probe_measures_table_friction(tmp_path: Path, name: str) -> None:
    trial = load_trial(
        CONFIGS / "trials" / "explore-icetea.yaml", [parse_override(f"object={CONFIGS}/objects/{name}.yaml")]
    )
    sensors = trial.robot.sensors.fingertip
    probe = PushProbe(
        trial.object.shape, trial.robot.arm.geometry, trial.robot.finger.radius, sensors.force_noise, 1 / sensors.rate
    )
    with LogWriter(tmp_path / "probe.mcap", "explore", 0, trial.resolved_yaml) as log:
        TrialLoop(trial, probe, log, 0).run()
    assert probe.done
    weight = trial.object.mass * GRAVITY
    breakaway, _ = breakaway_and_sliding(*probe.record.arrays("load"), noise=sensors.force_noise)
    t, force, _ = probe.record.arrays("slide")
    sliding = force[t > t[0] + 0.5].mean()  # after the speed-up settles
    # Tolerances: the Exploration issue's bar (2 %) is for the whole chain; these runs measured
    # within 0.5 %, so 1 % leaves room for noise but would catch a biased simulator or estimator.
    assert breakaway.value / weight == pytest.approx(trial.object.table.static, rel=0.01)
    assert sliding / weight == pytest.approx(trial.object.table.kinetic, rel=0.01)

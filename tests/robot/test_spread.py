"""The finger friction's push-to-push variation (``pushcli.robot.spread``) on synthetic pushes.

The pushes are made by the model itself: each push gets its own finger friction, drawn from a known
lognormal distribution, and its recorded poses are the model's open-loop prediction under it (with
a little camera noise). The estimate must give that distribution back, and the spread it predicts
must cover pushes drawn the same way.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushcli.analysis.spread import FinalSpread, crps_gaussian, crps_samples
from pushcli.errors import InputError
from pushcli.model.params import Variation
from pushcli.model.shapes import Rectangle
from pushcli.robot.fit import Batch, Parameters, RecordedPush
from pushcli.robot.spread import estimate_variation, sample_finals

pytest.importorskip("scipy")

SHAPE = Rectangle((0.08, 0.08))
BASE = Parameters(1.0, 0.3, 0.0, 0.0, 0.005)
MEDIAN, SIGMA = 0.3, 0.5  # the pushes' finger friction: lognormal


def _tips(offset: float, angle: float) -> np.ndarray:
    """A straight push at 50 mm/s for 1.2 s, ``angle`` off the -x face's normal, its line
    ``offset`` from the centre; the finger starts 1 mm off the face (t, x, y, fx, fy)."""
    t = np.arange(0.0, 1.2, 0.01)
    x0 = -0.04 - BASE.radius - 0.001
    d = 0.05 * t
    return np.column_stack([t, x0 + d * math.cos(angle), offset + d * math.sin(angle), 0 * t, 0 * t])


def _pushes(k: int, rng: np.random.Generator, noise: float = 2e-4) -> tuple[list[RecordedPush], np.ndarray]:
    """``k`` pushes, each of its own friction (returned beside them), slanted so that the finger
    sticks in some and slips in others."""
    mus = MEDIAN * np.exp(SIGMA * rng.standard_normal(k))
    blanks = []
    for j in range(k):
        tips = _tips(rng.uniform(-0.02, 0.02), rng.uniform(-0.7, 0.7))
        blanks.append(RecordedPush(f"push-{j}", tips, np.array([[0.0, 0, 0, 0], [tips[-1, 0], 0, 0, 0]])))
    batch = Batch(blanks)
    variants = [Parameters(1.0, float(m), 0.0, 0.0, BASE.radius) for m in mus]
    out = batch.predict(SHAPE, variants, 1.0)
    pushes = []
    for j, blank in enumerate(blanks):
        own = out[::6, j, j]  # every 6th sample as a camera pose, under the push's own friction
        poses = np.column_stack([batch.time[::6, j], own + noise * rng.standard_normal(own.shape)])
        poses[0, 1:] = 0.0
        pushes.append(RecordedPush(blank.name, blank.tips, poses))
    return pushes, mus


def test_the_variation_estimate_recovers_a_known_friction_spread() -> None:
    pushes, mus = _pushes(40, np.random.default_rng(3))
    found = estimate_variation(pushes, SHAPE, 1.0, BASE)
    v = found.variation
    assert v.pushes == 40
    assert v.finger_mu_median == pytest.approx(MEDIAN, rel=0.15)
    assert v.finger_mu_sigma_log == pytest.approx(SIGMA, abs=0.15)
    # Each push's own best value counted alike lands low: a push whose finger sticks is as well
    # fitted by any friction above its slip's, and its best is the lowest of them.
    naive = estimate_variation(pushes, SHAPE, 1.0, BASE, method="best").variation
    assert abs(math.log(naive.finger_mu_median / MEDIAN)) > 2 * abs(math.log(v.finger_mu_median / MEDIAN))
    # The model made these pushes: its own error is the camera noise's (0.2 mm), not more.
    assert v.position_std < 1e-3 and v.angle_std < math.radians(1.0)
    assert v.travel == pytest.approx(0.05 * 1.19, rel=0.05)
    # Each push's best friction follows its own where the push pins it down.
    best = np.array(found.per_push_mu)
    assert np.median(np.abs(np.log(best / mus))) < 0.3


def test_a_single_friction_gives_a_narrow_variation_and_few_pushes_are_refused() -> None:
    rng = np.random.default_rng(5)
    pushes, _ = _pushes(20, rng)
    # The same pushes refitted as if all had the median friction: recorded = the median's prediction.
    same = Batch(pushes).predict(SHAPE, [BASE], 1.0)
    flat = []
    for j, p in enumerate(pushes):
        idx = np.searchsorted(Batch([p]).time[:, 0], p.poses[:, 0])
        flat.append(RecordedPush(p.name, p.tips, np.column_stack([p.poses[:, 0], same[idx, 0, j]])))
    v = estimate_variation(flat, SHAPE, 1.0, BASE).variation
    assert v.finger_mu_median == pytest.approx(0.3, rel=0.1)
    assert v.finger_mu_sigma_log < 0.15
    with pytest.raises(InputError, match="at least 2 pushes"):
        estimate_variation(flat[:1], SHAPE, 1.0, BASE)


def test_the_predicted_spread_covers_new_pushes_drawn_alike_and_repeats_with_its_seed() -> None:
    pushes, _ = _pushes(30, np.random.default_rng(11))
    v = estimate_variation(pushes, SHAPE, 1.0, BASE).variation
    new, _ = _pushes(40, np.random.default_rng(12))
    inside = {"50": [], "90": []}
    for i, push in enumerate(new):
        point, finals = sample_finals(push, SHAPE, 1.0, BASE, v, 200, np.random.default_rng(i), push.poses[-1, 0])
        again = sample_finals(push, SHAPE, 1.0, BASE, v, 200, np.random.default_rng(i), push.poses[-1, 0])
        np.testing.assert_array_equal(finals, again[1])
        spread = FinalSpread.of(point, finals, push.poses[-1, 1:])
        assert spread.covered is not None
        for k in inside:
            inside[k].append(np.mean([spread.covered[c][k] for c in ("x", "y", "theta")]))
    assert 0.35 <= np.mean(inside["50"]) <= 0.75
    assert np.mean(inside["90"]) >= 0.8
    with pytest.raises(InputError, match="at least 1 draw"):
        sample_finals(new[0], SHAPE, 1.0, BASE, v, 0, np.random.default_rng(0))


def test_crps_of_samples_approaches_the_normals_closed_form() -> None:
    draws = np.random.default_rng(0).normal(1.0, 2.0, 20000)
    for y in (-3.0, 0.5, 1.0, 4.0):
        assert crps_samples(draws, y) == pytest.approx(crps_gaussian(1.0, 2.0, y), rel=0.02)
    # A sharper forecast centred on the outcome scores better; one off-centre worse.
    assert crps_gaussian(0.0, 0.1, 0.0) < crps_gaussian(0.0, 1.0, 0.0) < crps_gaussian(3.0, 0.1, 0.0)


def test_a_final_spread_reads_back_from_its_json() -> None:
    rng = np.random.default_rng(1)
    spread = FinalSpread.of([0.1, 0.2, 0.3], rng.normal(size=(50, 3)), [0.0, 0.0, 0.0])
    assert FinalSpread.from_json(spread.to_json()) == spread
    data = spread.to_json()
    assert set(data["x"]) == {"q05", "q25", "q50", "q75", "q95"}
    assert data["x"]["q05"] <= data["x"]["q25"] <= data["x"]["q50"] <= data["x"]["q75"] <= data["x"]["q95"]


def test_the_own_error_scales_with_the_travel_while_pushing_not_the_way_there_or_jitter() -> None:
    # A push of 1.2 s at 50 mm/s (60 mm), then the same push after a 100 mm approach from behind
    # and with 0.3 mm of sensor jitter on every sample: the finger pushes over the same 60 mm.
    tips = _tips(0.0, 0.0)
    pushes = [RecordedPush("push", tips, np.array([[0.0, 0, 0, 0], [tips[-1, 0], 0, 0, 0]]))]
    t0 = np.arange(0.0, 2.0, 0.01)  # the approach: 100 mm in 2 s, ending where the push starts
    way = np.column_stack([t0, tips[0, 1] - 0.1 + 0.05 * t0, 0 * t0, 0 * t0, 0 * t0])
    later = tips.copy()
    later[:, 0] += 2.0
    longer = np.vstack([way, later])
    longer[:, 1:3] += 3e-4 * np.random.default_rng(3).standard_normal((len(longer), 2))
    pushes.append(RecordedPush("approach", longer, np.array([[0.0, 0, 0, 0], [longer[-1, 0], 0, 0, 0]])))
    travels = []
    for push in pushes:
        batch = Batch([push])
        _, pushing = batch.predict_pushing(SHAPE, [BASE], 1.0)
        travels.append(float(batch.pushed_travel(pushing[:, 0])[0]))
        path = float(np.hypot(*np.diff(push.tips[:, 1:3], axis=0).T).sum())
        assert travels[-1] <= path + 1e-12
    assert travels[0] == pytest.approx(0.0595, abs=1e-3)  # the 119 steps: within CONTACT_GAP, it pushes from the first
    assert travels[1] == pytest.approx(travels[0], abs=2e-3)
    v = Variation(0.3, 0.0, 0.002, 0.02, travels[0], 20)  # no friction spread: the own error alone
    widths = []
    for push in pushes:
        point, finals = sample_finals(push, SHAPE, 1.0, BASE, v, 4000, np.random.default_rng(0))
        widths.append(np.std(finals - point, axis=0))
    np.testing.assert_allclose(widths[0], [0.002, 0.002, 0.02], rtol=0.05)
    np.testing.assert_allclose(widths[1], widths[0], rtol=0.05)

"""The command line end to end: --version, help, and `pushcli model` against independent numerics."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from pushcli import __version__
from pushcli.cli import app

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
ICETEA = CONFIGS / "objects" / "icetea.yaml"
HEX = CONFIGS / "objects" / "mcube-hex.yaml"
G = 9.80665  # standard gravity, ISO 80000-3
runner = CliRunner()


def run(*args: str) -> tuple[int, str]:
    result = runner.invoke(app, list(args))
    return result.exit_code, result.output


def model_json(path: Path, *args: str) -> dict:  # type: ignore[type-arg]
    result = runner.invoke(app, ["model", str(path), *args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout[result.stdout.index("{") :])


def test_version() -> None:
    assert run("--version") == (0, f"pushcli {__version__}\n")


def test_help_groups_the_commands() -> None:
    code, out = run("--help")
    assert code == 0
    assert "Configs and the model" in out
    assert "validate" in out and "model" in out


def test_unknown_command_is_a_usage_error() -> None:
    code, _ = run("fly")
    assert code == 2


# --- independent computation of eqs. 2 (corrected), 3b, 6, 10a, 16 straight from the paper -----


def midpoint_mean_distance(vertices: np.ndarray, n: int = 1500) -> float:
    """Mean |r| over a convex polygon by the midpoint rule on an n x n grid of its bounding box,
    keeping cells whose centre is inside (Richardson-free, so only good to ~1e-5 for polygons)."""
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    xs = lo[0] + (np.arange(n) + 0.5) * (hi[0] - lo[0]) / n
    ys = lo[1] + (np.arange(n) + 0.5) * (hi[1] - lo[1]) / n
    x, y = np.meshgrid(xs, ys)
    inside = np.ones_like(x, dtype=bool)
    for a, b in zip(vertices, np.roll(vertices, -1, axis=0), strict=True):
        inside &= (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) >= 0
    return float(np.hypot(x, y)[inside].mean())


def paper_M(c: np.ndarray, f_max: float, m_max: float) -> np.ndarray:
    """M = m_max^2 A C B^-1 with A (3b), C (6), B (10a) typed from the paper."""
    A = np.diag([2 / f_max**2, 2 / f_max**2, 2 / m_max**2])
    C = np.array([[1, 0], [0, 1], [-c[1], c[0]]])
    r2 = m_max**2 / f_max**2
    B = np.array([[2 * (r2 + c[1] ** 2), -2 * c[0] * c[1]], [-2 * c[0] * c[1], 2 * (r2 + c[0] ** 2)]])
    return m_max**2 * A @ C @ np.linalg.inv(B)


def test_model_matches_the_paper_for_the_ice_tea_box() -> None:
    mass, mu_s, mu_k, l1, l2 = 0.400, 0.298, 0.269, 0.09, 0.09  # configs/objects/icetea.yaml
    c, v = np.array([-0.045, 0.012]), np.array([0.02, 0.004])
    out = model_json(ICETEA, "--contact", *map(str, c), "--push", *map(str, v), "--pose", "0.5", "0.1", "0.4")
    f_n = mass * G
    # eq. (2a) with the corrected denominator 12 l1 l2 (docs/model.md#eq-2a)
    bracket = l2**3 * math.asinh(l1 / l2) + l1**3 * math.asinh(l2 / l1) + 2 * l1 * l2 * math.hypot(l1, l2)
    for name, mu in (("static", mu_s), ("kinetic", mu_k)):
        assert out["f_max_n"][name] == pytest.approx(mu * f_n, rel=1e-6)  # eq. (2b)
        assert out["m_max_nm"][name] == pytest.approx(mu * f_n * bracket / (12 * l1 * l2), rel=1e-6)
    f, m = mu_s * f_n, mu_s * f_n * bracket / (12 * l1 * l2)
    assert out["contact_state"] == "stick"
    twist = paper_M(c, f, m) @ v  # eq. (16)
    np.testing.assert_allclose(out["twist_object"], twist, rtol=1e-6, atol=1e-12)
    theta = 0.4  # eq. (17): rotate by the object's orientation
    R = np.array([[math.cos(theta), -math.sin(theta), 0], [math.sin(theta), math.cos(theta), 0], [0, 0, 1]])
    np.testing.assert_allclose(out["twist_table"], R @ twist, rtol=1e-6, atol=1e-12)


def test_model_matches_midpoint_integration_for_the_hexagon() -> None:
    vertices = 0.0605 * np.array([[math.cos(k * math.pi / 3), math.sin(k * math.pi / 3)] for k in range(6)])
    out = model_json(HEX, "--contact", "-0.04", "-0.03", "--push", "0.01", "0.01")
    # The grid rule is only accurate to ~1e-5 here; tests/model checks the polygon formula to 1e-6.
    assert out["m_max_over_f_max_m"] == pytest.approx(midpoint_mean_distance(vertices), rel=2e-5)
    # Contact (-0.04, -0.03) projects onto the face between corners 3 and 4 (normal at 210 degrees).
    assert out["contact"]["face"] == 3
    np.testing.assert_allclose(
        out["contact"]["normal"], [math.cos(7 * math.pi / 6), math.sin(7 * math.pi / 6)], atol=1e-5
    )  # corners rounded to 1 um


def test_model_slip_follows_eqs_19_to_21() -> None:
    mu_k = 0.567  # icetea kinetic finger friction, paper Table I
    c, v = np.array([-0.045, 0.0]), np.array([0.01, 0.05])  # far outside the cone: slides
    out = model_json(ICETEA, "--contact", *map(str, c), "--push", *map(str, v))
    rho = out["m_max_over_f_max_m"]
    x_in, t_left = np.array([1.0, 0.0]), np.array([0.0, 1.0])  # face 3 of the box: normal -x
    B = 2 * np.array([[rho**2 + c[1] ** 2, -c[0] * c[1]], [-c[0] * c[1], rho**2 + c[0] ** 2]])  # eq. (10a)
    edge = B @ (x_in + mu_k * t_left)  # eq. (19), the kinetic edge on the side the finger goes
    v_c = edge * (v @ x_in) / (edge @ x_in)  # eq. (21)
    assert out["contact_state"] == "slide_left"
    np.testing.assert_allclose(out["v_contact"], v_c, rtol=1e-6)
    np.testing.assert_allclose(out["slip_velocity"], v - v_c, rtol=1e-6, atol=1e-12)  # eq. (20)


def test_model_force_answers_eq_8() -> None:
    mass, mu_s, mu_k = 0.400, 0.298, 0.269
    l1 = l2 = 0.09
    c = np.array([-0.045, 0.02])
    r = (l2**3 * math.asinh(l1 / l2) + l1**3 * math.asinh(l2 / l1) + 2 * l1 * l2 * math.hypot(l1, l2)) / (12 * l1 * l2)

    def eq8(F: np.ndarray, mu: float) -> float:  # right side of eq. (8) over its left side
        f, m = mu * mass * G, mu * mass * G * r
        rhs = (
            (m**2 / f**2 + c[1] ** 2) * F[0] ** 2
            + (m**2 / f**2 + c[0] ** 2) * F[1] ** 2
            - 2 * c[0] * c[1] * F[0] * F[1]
        )
        return rhs / m**2

    F = np.array([0.9, 0.1])
    out = model_json(ICETEA, "--contact", *map(str, c), "--push", "0.01", "0", "--force", *map(str, F))
    assert out["force"]["ratio_static"] == pytest.approx(eq8(F, mu_s), rel=1e-9)
    assert out["force"]["ratio_kinetic"] == pytest.approx(eq8(F, mu_k), rel=1e-9)
    assert out["force"]["starts_motion"] is bool(eq8(F, mu_s) >= 1)
    assert out["force"]["sustains_motion"] is bool(eq8(F, mu_k) >= 1)
    assert out["force"]["inside_friction_cone"] is True


def test_model_human_output_and_projection_note() -> None:
    code, out = run("model", str(ICETEA), "--contact", "-0.05", "0.0", "--push", "0.02", "0", "--force", "2", "0")
    assert code == 0
    assert "stick" in out and "starts to slide" in out
    assert "5 mm outside" in out  # the finger centre given 5 mm outside the face is projected onto it


def test_model_set_override_and_bad_input(tmp_path: Path) -> None:
    light = model_json(ICETEA, "--contact", "-0.045", "0", "--push", "0.01", "0", "--set", "mass=0.2")
    assert light["f_max_n"]["static"] == pytest.approx(0.298 * 0.2 * G, rel=1e-12)
    code, out = run("model", str(ICETEA), "--contact", "0", "0", "--push", "1", "0", "--set", "mass=-1")
    assert code == 2 and "--set mass=-1: mass: Input should be greater than 0" in out
    code, out = run("model", str(CONFIGS / "robots" / "rosie.yaml"), "--contact", "0", "0", "--push", "1", "0")
    assert code == 2 and "this is a robot config, expected an object config" in out
    code, out = run("model", str(tmp_path / "none.yaml"), "--contact", "0", "0", "--push", "1", "0")
    assert code == 2 and "file not found" in out
    code, out = run("model", str(ICETEA), "--contact", "0")
    assert code == 2  # usage error from the parser
    assert "Traceback" not in out


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--contact", "nan", "0", "--push", "0.02", "0"], "--contact: expected finite numbers"),
        (["--contact", "-0.045", "0", "--push", "inf", "0"], "--push: expected finite numbers"),
        (["--contact", "0", "0", "--push", "1e300", "0", "--force", "1e300", "0"], "the numbers overflow"),
    ],
)
def test_model_refuses_non_finite_input(args: list[str], words: str) -> None:
    code, out = run("model", str(ICETEA), *args)
    assert code == 2 and words in out and "Traceback" not in out and "Warning" not in out


def test_model_at_a_corner_takes_the_face_the_push_loads() -> None:
    along_x = model_json(ICETEA, "--contact", "-0.045", "0.045", "--push", "0.02", "0")
    assert (along_x["contact"]["face"], along_x["contact_state"]) == (3, "stick")  # the -x face
    along_y = model_json(ICETEA, "--contact", "-0.045", "0.045", "--push", "0", "-0.02")
    assert along_y["contact"]["face"] == 2  # the +y face


def test_model_force_a_finger_cannot_apply_gets_no_verdict() -> None:
    out = model_json(ICETEA, "--contact", "-0.045", "0", "--push", "0.01", "0", "--force", "-1", "0")
    assert out["force"]["inside_friction_cone"] is False
    assert out["force"]["starts_motion"] is None and out["force"]["sustains_motion"] is None


@pytest.mark.parametrize("v_F", [[0.02, 0.0], [0.01, 0.02], [0.01, -0.02], [-0.01, 0.0]])
def test_model_json_names_the_contact_state(v_F: list[float]) -> None:
    from pushcli.cli.render import answer_json
    from pushcli.config import load_object
    from pushcli.model.query import query_push

    answer = query_push(load_object(ICETEA).nominal_model(), [-0.05, 0.01], v_F, (0.3, -0.1, 0.4), (1.3, 0.1))
    assert answer_json(answer)["contact_state"] == answer.state.name.lower()

"""Tests of pushcli.model.query: the one-push answer is the model's functions wired together."""

from __future__ import annotations

import numpy as np
import pytest

from pushcli.model.contact import ContactState, finger_contact
from pushcli.model.kinematics import object_twist
from pushcli.model.limit_surface import start_stop_ratio
from pushcli.model.params import FrictionPair, ObjectModel
from pushcli.model.query import query_push
from pushcli.model.se2 import rotate_twist
from pushcli.model.shapes import Rectangle

# paper Table I, ice tea: 0.419 kg; object-table 0.298 / 0.269; finger-object 0.693 / 0.567.
# Footprint 0.09 x 0.09 m (docs/model.md#reference-objects).
ICE_TEA = ObjectModel(Rectangle((0.09, 0.09)), 0.419, FrictionPair(0.298, 0.269), FrictionPair(0.693, 0.567))


@pytest.mark.parametrize("v_F", [[0.02, 0.0], [0.01, 0.02], [0.01, -0.02], [-0.01, 0.0]])
def test_query_push_wires_the_model(v_F: list[float]) -> None:
    X_TO = (0.3, -0.1, 0.4)
    F_C = (1.3, 0.1)
    answer = query_push(ICE_TEA, [-0.05, 0.01], v_F, X_TO, F_C)
    # The given point (5 mm outside the -x face) is projected onto that face.
    assert answer.face == 3
    np.testing.assert_allclose(answer.contact, [-0.045, 0.01])
    assert answer.distance == pytest.approx(0.005)
    c, n = np.array([-0.045, 0.01]), np.array([-1.0, 0.0])
    # Static finger friction decides stick/slip, the kinetic one sets the sliding edge.
    motion = finger_contact(c, n, v_F, ICE_TEA.rho, 0.693, 0.567)
    assert answer.state == ContactState(int(motion.state))
    np.testing.assert_allclose(answer.v_contact, motion.v_C, atol=1e-15)
    np.testing.assert_allclose(answer.v_slide, motion.v_slide, atol=1e-15)
    twist = object_twist(c, motion.v_C, ICE_TEA.rho)
    np.testing.assert_allclose(answer.twist, twist, atol=1e-15)
    np.testing.assert_allclose(answer.twist_table, rotate_twist(0.4, twist), atol=1e-15)
    assert answer.force is not None
    assert answer.force.ratio_static == pytest.approx(float(start_stop_ratio(F_C, c, ICE_TEA.f_max(), ICE_TEA.m_max())))
    assert answer.force.ratio_kinetic > answer.force.ratio_static  # smaller kinetic semi-axes
    assert answer.force.inside_friction_cone  # 0.1 / 1.3 < 0.693


@pytest.mark.parametrize("cof", [(0.0, 0.0), (0.012, -0.008)])
def test_query_push_twist_is_the_model_step_s_with_its_centre_of_friction(cof: tuple[float, float]) -> None:
    from pushcli.robot.predict.paper import Rows, push_steps

    obj = ObjectModel(Rectangle((0.09, 0.09)), 0.419, FrictionPair(0.298, 0.269), FrictionPair(0.3, 0.3), 1.2, cof)
    pose, v_O, radius, dt = np.array([0.3, -0.1, 0.4]), np.array([0.02, 0.012]), 0.005, 1e-7
    answer = query_push(obj, [-0.045, 0.01], v_O, pose)
    assert answer.state != ContactState.SEPARATE
    c, s = np.cos(pose[2]), np.sin(pose[2])
    R = np.array([[c, -s], [s, c]])
    finger = pose[:2] + R @ (np.array(answer.contact) + radius * np.array(answer.normal))
    v_T = R @ v_O
    one = np.ones(1)
    rows = Rows(obj.rho * one, obj.m_max(kinetic=True) * one, np.array([cof]), 0.3 * one, 0.3 * one, radius * one)
    moved, pushing, _ = push_steps(obj.shape, rows, pose[None], finger + v_T * dt, v_T, dt)
    assert pushing[0]
    np.testing.assert_allclose((moved[0] - pose) / dt, answer.twist_table, rtol=1e-4, atol=1e-9)

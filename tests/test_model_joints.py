"""Validated joint conversions around the core's step scale."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from conro.model import joints


def test_straight_and_ends():
    assert joints.steps_to_deg(127) == 0.0
    assert joints.steps_to_deg(0) == pytest.approx(-65.0)
    assert joints.steps_to_deg(254) == pytest.approx(65.0)
    assert joints.deg_to_steps(0.0) == 127
    assert (joints.DEG_MIN, joints.DEG_MAX) == (pytest.approx(-65.0), pytest.approx(65.0))


@pytest.mark.parametrize("bad", [-1, 255, 1000, 1.5, "10", None, True])
def test_invalid_steps_raise(bad):
    with pytest.raises(ValueError, match="joint step"):
        joints.check_step(bad)
    with pytest.raises(ValueError):
        joints.steps_to_deg(bad)


@pytest.mark.parametrize("bad", [70.0, -66.0, math.inf, -math.inf])
def test_angles_out_of_range_raise_unless_clamped(bad):
    with pytest.raises(ValueError, match="outside"):
        joints.deg_to_steps(bad)
    assert joints.deg_to_steps(bad, clamp=True) == (254 if bad > 0 else 0)


@pytest.mark.parametrize("bad", [math.nan, "3", None, True])
def test_non_numbers_raise(bad):
    with pytest.raises(ValueError, match="not a number"):
        joints.deg_to_steps(bad)


def test_joint_index():
    assert joints.joint_index("pitch") == joints.PITCH == joints.joint_index(0)
    assert joints.joint_index("yaw") == joints.YAW == joints.joint_index(1)
    for bad in ("roll", 2, True, 0.0):
        with pytest.raises(ValueError, match="unknown joint"):
            joints.joint_index(bad)


@given(st.integers(0, 254))
def test_step_degree_round_trip(step):
    assert joints.deg_to_steps(joints.steps_to_deg(step)) == step


@given(st.integers(0, 253))
def test_steps_to_deg_is_increasing(step):
    assert joints.steps_to_deg(step) < joints.steps_to_deg(step + 1)


@given(st.floats(-65.0, 65.0))
def test_deg_to_steps_is_nearest_step(deg):
    step = joints.deg_to_steps(deg)
    assert 0 <= step <= 254
    assert abs(joints.steps_to_deg(step) - deg) <= joints.DEG_PER_STEP / 2 + 1e-9


@given(st.floats(allow_nan=False))
def test_clamped_conversion_always_gives_a_valid_step(deg):
    assert joints.check_step(joints.deg_to_steps(deg, clamp=True)) == joints.deg_to_steps(
        deg, clamp=True
    )

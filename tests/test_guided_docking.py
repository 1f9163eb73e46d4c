"""Sensor-guided docking from perturbed poses: an 8-module snake bends into its ring with
errors, and m1 finds m8's front connector by its infrared readings, or gives up cleanly
when the errors put the partner beyond what its own joints can reach."""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conro.core.params import LinkParams
from conro.scenario import run_scenario


def ring(m1_yaw=0.0, m1_pitch=0.0, m5_yaw=0.0, physics=None):
    """snake:8 into loop:8 by a hand-written plan: every yaw at 45 degrees, plus errors on
    the acting module m1 (its own joints, which guidance moves) and on m5 (which opens or
    closes the whole ring), then m1's guided dock."""
    poses = []
    for k in range(1, 9):
        yaw = 45.0 + (m1_yaw if k == 1 else 0.0) + (m5_yaw if k == 5 else 0.0)
        pitch = m1_pitch if k == 1 else 0.0
        poses.append({"path": ["f"] * (k - 1), "pose": {"pitch": pitch, "yaw": yaw}})
    dock = {"path": [], "connector": "b", "do": "dock", "to": {"path": ["f"] * 7, "connector": "f"}}
    task = {"module": "m1", "name": "reconfigure", "then": "move",
            "plan": [{"together": poses, "over": 2.0}, dock]}  # fmt: skip
    source = {"name": "guided", "seed": 3, "robot": "snake:8", "until": 30.0,
              "events": [{"at": 1.0, "task": task}]}  # fmt: skip
    if physics is not None:
        source["physics"] = physics
    return source


def outcome(source, physics=False):
    result = run_scenario(source, physics=physics, trace=True)
    ends = [r for r in result.world.obs.dicts() if r["ev"] in ("plan_done", "plan_failed")]
    (end,) = ends  # exactly one outcome, whatever happened
    return end["ev"], end["t"], result.to_dict()["epochs"][-1]


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    # m1's yaw error: it overlaps m8 beyond +20; beyond -40, with the ring opened by m5 and
    # m1 pitched too, the partner's emitter leaves its receiver's cone (mapped on a grid)
    st.floats(-40.0, 20.0),
    st.floats(-20.0, 20.0),  # m1's pitch error
    st.floats(-6.0, 6.0),  # m5's yaw error: the ring opens or closes by it
)
def test_guidance_docks_from_poses_within_its_reach(m1_yaw, m1_pitch, m5_yaw):
    what, t, last = outcome(ring(m1_yaw, m1_pitch, m5_yaw))
    assert what == "plan_done" and t < 10.0
    assert "m8.f-m1.b" in last["links"] and last["components"][0]["gait"] == "rolling"


@pytest.mark.parametrize("m5_yaw", [-10.0, -25.0])
def test_guidance_gives_up_cleanly_beyond_its_reach(m5_yaw):
    # the ring is left open by more than m1's joints can make up: nothing catches, the
    # step fails at the guidance's deadline, and the snake takes up `move` as it is
    what, t, last = outcome(ring(m5_yaw=m5_yaw))
    assert what == "plan_failed"
    assert t == pytest.approx(1.0 + 2.0 + LinkParams().guide_timeout, abs=2.0)
    assert "m8.f-m1.b" not in last["links"]
    assert last["components"][0]["task"] == "move"


def test_guidance_absorbs_servo_zero_errors_in_physics():
    from conro.physics.perturb import servo_zero_errors

    source = ring(physics={"timestep": 0.008, "control_period": 0.016})
    result = run_scenario(
        source, physics=True, trace=True, setup=lambda w: servo_zero_errors(w, 5, 3.0)
    )
    evs = [r["ev"] for r in result.world.obs.dicts()]
    assert "plan_done" in evs and "m8.f-m1.b" in result.to_dict()["epochs"][-1]["links"]


def test_the_scenario_sets_the_receivers_model_and_blind_receivers_cannot_guide():
    # m1 starts 30 degrees off: the default receivers steer it in; receivers that see
    # nothing (`infrared: {loss: 1}`) leave it where it is, and the step fails cleanly
    what, _, last = outcome(ring(m1_yaw=-30.0))
    assert what == "plan_done" and "m8.f-m1.b" in last["links"]
    what, t, last = outcome(dict(ring(m1_yaw=-30.0), infrared={"loss": 1.0}))
    assert what == "plan_failed" and "m8.f-m1.b" not in last["links"]
    assert last["components"][0]["task"] == "move"


def test_a_short_sighted_receiver_is_the_hosts_own():
    from conro.scenario import load_scenario
    from conro.scenario.run import _world

    loaded = load_scenario(dict(ring(), infrared={"range": 0.05, "noise": 0.0}))
    assert (loaded.infrared.range, loaded.infrared.noise, loaded.infrared.loss) == (0.05, 0, 0.05)
    assert _world(loaded, False, None).body.ir is loaded.infrared
    physics = load_scenario(dict(ring(), infrared={"range": 0.05}, physics={"timestep": 0.008}))
    assert _world(physics, False, physics.physics).body.ir is physics.infrared


def test_a_move_agreed_during_a_plan_stops_its_guided_dock():
    source = ring(m1_yaw=-30.0)  # m1 has to steer: its guided dock would take a while
    source["events"][0]["task"]["plan"].append({"path": ["f"], "pose": {"yaw": 0}, "over": 1.0})
    source["events"].append({"at": 3.3, "task": {"module": "m4", "name": "move", "priority": 3}})
    source["until"] = 15.0
    trace = list(run_scenario(source, trace=True).world.obs.dicts())
    (agreed,) = [r["t"] for r in trace if r["m"] == "m1" and r["ev"] == "behaviour"]
    assert [r["m"] for r in trace if r["ev"] == "plan_superseded"] == ["m1"]
    after = {r["ev"] for r in trace if r["t"] > agreed}
    assert not after & {"guiding", "sensed", "dock", "motion", "plan_done", "plan_failed"}

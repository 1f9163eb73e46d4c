"""ModuleState: joints and message counters."""

import pytest

from conro.model.module import ModuleState


def test_starts_straight_with_no_messages():
    s = ModuleState()
    assert (s.pitch, s.yaw, s.messages_sent, s.messages_received) == (127, 127, 0, 0)
    assert not hasattr(s, "__dict__")  # __slots__: many modules


def test_move_validates_or_clamps():
    s = ModuleState()
    assert s.move("pitch", 10) == 10 and s.pitch == 10
    assert s.move(1, 200) == 200 and s.yaw == 200 and s.joint("yaw") == 200
    with pytest.raises(ValueError, match="joint step"):
        s.move("yaw", 300)
    assert s.yaw == 200  # a refused move changes nothing
    assert s.move("yaw", 300, clamp=True) == 254
    assert s.move("pitch", -5, clamp=True) == 0
    with pytest.raises(ValueError, match="unknown joint"):
        s.move("roll", 5)


def test_counters_copy_and_equality():
    s = ModuleState()
    s.count_sent()
    s.count_sent(2)
    s.count_received()
    assert (s.messages_sent, s.messages_received) == (3, 1)
    c = s.copy()
    assert c == s and c is not s
    c.count_received()
    assert c != s
    assert s.to_dict() == {"pitch": 127, "yaw": 127, "messages_sent": 3, "messages_received": 1}
    assert "sent=3" in repr(s)


def test_bad_initial_step():
    with pytest.raises(ValueError):
        ModuleState(pitch=255)

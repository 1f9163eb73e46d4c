"""The core's small parts, each against its definition: the CRC, names of kinds and tasks,
the joint scale, the random generator (against an independent xorshift32), the connector
numbering, the link parameters and their loss thresholds, message layouts and their
saturating fields, decision rules, the gait verdict and the roles.
"""

import math

import pytest

from conro.core import joints, messages, ports, registry, rng, rules, shape, tasks, wire
from conro.core.params import LinkParams


def crc8_bitwise(data):
    crc = 0
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x07) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def test_the_crc_is_crc8_with_polynomial_0x07():
    table = wire.crc8_table()
    assert len(table) == 256 and table[0] == 0 and table[1] == 0x07 and table[0x80] == 0x89
    assert wire.crc8(b"123456789", 9) == 0xF4  # the check value of CRC-8/SMBUS
    for data in (b"", b"\x00", b"\xff\x01", bytes(range(40))):
        assert wire.crc8(data, len(data)) == crc8_bitwise(data)
    assert wire.crc8(b"ab", 1) == crc8_bitwise(b"a")


def test_a_frame_is_its_payload_and_four_bytes_and_refused_beyond_max_frame():
    assert len(wire.encode_frame(63, 1, bytes(wire.MAX_FRAME - 4), 1, 65535)) == wire.MAX_FRAME
    with pytest.raises(ValueError):
        wire.encode_frame(1, 0, bytes(wire.MAX_FRAME - 3))
    frame = wire.encode_frame(5, 1, b"xy", 1, 0xABCD)
    assert frame[0] == 5 << 2 | 1 << 1 | 1 and frame[1:3] == b"\xab\xcd" and frame[3:5] == b"xy"
    assert wire.decode_frame(frame[:3]) is None
    assert wire.decode_frame(bytes(3) + bytes((0,))) == (0, 0, 0, 0, b"")


def test_the_codec_takes_any_bytes_like_and_hands_out_bytes():
    # A host may hand in a frame or a payload as a bytearray or a memoryview: the CRC, the
    # frame and the decoded payload are those of the same bytes, and always bytes.
    frame = wire.encode_frame(5, 1, b"xy", 1, 0xABCD)
    for like in (bytearray, memoryview):
        assert wire.crc8(like(frame), len(frame) - 1) == wire.crc8(frame, len(frame) - 1)
        made = wire.encode_frame(5, 1, like(b"xy"), 1, 0xABCD)
        assert made == frame and type(made) is bytes
        got = wire.decode_frame(like(frame))
        assert got == (5, 1, 1, 0xABCD, b"xy") and type(got[4]) is bytes


def test_kinds_and_tasks_have_names_and_unknown_ones_get_a_number():
    assert [registry.kind_name(k) for k in range(1, 10)] == [
        "ping",
        "app",
        "explore",
        "echo",
        "start",
        "sync",
        "plan",
        "plan_done",
        "move",
    ]
    assert registry.kind_name(0) == "kind0" and registry.kind_name(40) == "kind40"
    assert registry.kind_name(10) == "kind10"  # one past the last kind
    assert [tasks.task_name(c) for c in range(4)] == ["none", "move", "stop", "reconfigure"]
    assert tasks.task_name(4) == "task4" and tasks.task_name(-1) == "task-1"
    assert [tasks.task_code(n) for n in ("move", "stop", "reconfigure")] == [1, 2, 3]
    with pytest.raises(ValueError):
        tasks.task_code("none")
    assert tasks.make_task("stop", -32768) == (2, -32768)
    assert tasks.make_task("move", 32767) == (1, 32767)
    for bad in (-32769, 32768):
        with pytest.raises(ValueError):
            tasks.make_task("move", bad)


def test_joint_steps_span_130_degrees_with_127_straight():
    assert joints.step_to_deg(127) == 0.0
    assert joints.step_to_deg(254) == pytest.approx(65.0)
    assert joints.step_to_deg(0) == pytest.approx(-65.0)
    assert joints.deg_to_step(0) == 127
    assert joints.deg_to_step(65) == 254 and joints.deg_to_step(-65) == 0
    assert joints.deg_to_step(90) == 254 and joints.deg_to_step(-90) == 0
    assert joints.deg_to_step(1.0) == 129  # 1° is 1.95 steps: rounded
    assert [joints.clamp_step(s) for s in (-1, 0, 254, 255, 12.7)] == [0, 0, 254, 254, 12]


def _mix(x):
    x &= 0xFFFFFFFF
    for shift, mul in ((16, 0x7FEB352D), (15, 0x846CA68B)):
        x ^= x >> shift
        x = (x * mul) & 0xFFFFFFFF
    return x ^ (x >> 16)


def test_the_generator_is_xorshift32_seeded_through_a_hash():
    r = rng.Rng(12345)
    x = _mix(12345)
    for _ in range(100):
        x ^= (x << 13) & 0xFFFFFFFF
        x ^= x >> 17
        x ^= (x << 5) & 0xFFFFFFFF
        assert r.next32() == x
    zero = next(s for s in range(1 << 20) if _mix(s) == 0) if _mix(0) else 0
    assert rng.Rng(zero).state == 0x6D2B79F5  # xorshift must never hold 0
    u = rng.Rng(7)
    values = [u.uniform() for _ in range(1000)]
    assert all(0.0 <= v < 1.0 for v in values) and 0.45 < sum(values) / 1000 < 0.55
    v = rng.Rng(7)
    assert v.uniform() == rng.Rng(7).next32() / 4294967296.0
    assert rng.derive_seed(3, 5) == _mix(_mix(3) ^ _mix(5 + 0x9E3779B9))
    assert rng.derive_seed(3, 5) != rng.derive_seed(3, 6) != rng.derive_seed(4, 6)


def test_connectors_are_numbered_b_l_r_f():
    assert (ports.B, ports.L, ports.R, ports.F) == (0, 1, 2, 3)
    assert [ports.name(c) for c in ports.CONNECTORS] == ["b", "l", "r", "f"]
    assert [ports.index(x) for x in "blrf"] == [0, 1, 2, 3]
    for bad in ("x", "", "bl"):
        with pytest.raises(ValueError):
            ports.index(bad)
    assert [ports.is_male(c) for c in range(4)] == [False, True, True, True]


def test_link_parameters_and_their_derived_times():
    p = LinkParams()
    assert (p.baud, p.t1, p.t2, p.t3, p.probe_period, p.loss, p.drift_ppm) == (
        9600,
        0.05,
        0.05,
        0.002,
        0.5,
        0.0,
        100,
    )
    assert p.tick == 0.4 and p.bit == 1 / 9600 and p.frame_time(48) == 0.05
    LinkParams(t3=0.0)
    for bad in (
        {"baud": 0},
        {"t1": 0},
        {"t2": -1},
        {"t3": -0.001},
        {"probe_period": 0},
        {"loss": -0.1},
        {"loss": 1.0},
    ):
        with pytest.raises(ValueError):
            LinkParams(**bad)


def test_misses_needed_is_the_fewest_losses_in_a_row_rarer_than_the_suspicion_rate():
    p = LinkParams()
    assert p.misses_needed(0.0) == 1 and p.misses_needed(-0.1) == 1
    for loss in (0.01, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8):
        m = p.misses_needed(loss)
        assert loss**m <= p.suspicion * (1 + 1e-9) and (m == 1 or loss ** (m - 1) > p.suspicion)
    assert p.misses_needed(0.1) == 2 and p.misses_needed(0.3) == 4
    assert p.misses_needed(0.89) == math.ceil(math.log(p.suspicion) / math.log(0.89))
    assert p.misses_needed(0.9) == p.max_misses == p.misses_needed(0.99) == 40
    assert LinkParams(suspicion=0.001).misses_needed(0.1) == 3
    assert LinkParams(max_misses=5).misses_needed(0.8) == 5
    assert p.silence_limit(1) == p.probe_period
    assert p.silence_limit(4) == pytest.approx(p.probe_period + 3 * p.tick)


def test_message_layouts_round_trip_and_saturate_what_is_only_compared():
    key = (-3, 7, 9, 0xFFFFFFFF)
    assert messages.decode_explore(messages.encode_explore(2, key, 5)) == (2, key, 5)
    counts = (70000, 9, 70000, 70000, 300, 300)
    echo = messages.decode_echo(messages.encode_echo(key, 1, counts, 3, (2, 1, -4, 0)))
    assert echo == (key, 1, (70000, 9, 65535, 65535, 255, 255), 3, (2, 1, 0, 0))
    echo = messages.decode_echo(messages.encode_echo(key, 1, (1,) * 6, 0, (2, 1, 70000, 0)))
    assert echo[4] == (2, 1, 65535, 0)
    start = messages.decode_start(
        messages.encode_start(1, key, 6, 40, 3, 4, (1, 1, 70000, 40000), -5, 0.5)
    )
    assert start == (1, key, 6, 40, 3, 4, (1, 1, 65535, 32767), -5, 0.5, 0.0)
    low = messages.decode_start(messages.encode_start(1, key, 6, 4, 3, 4, (1, 0, -1, -40000), 0, 0))
    assert low[6] == (1, 0, 0, -32768)
    sync = messages.encode_sync(key)
    assert messages.decode_sync(sync) == (key, 0.0)
    assert messages.decode_sync(messages.stamp(sync, 2.5)) == (key, 2.5)
    for decode in (
        messages.decode_explore,
        messages.decode_echo,
        messages.decode_start,
        messages.decode_sync,
    ):
        assert decode(b"\x00") is None
    assert registry.STAMPED_KINDS == (registry.K_START, registry.K_SYNC)


def test_a_rule_gives_its_behaviour_and_the_phase_of_its_formula():
    ANY = rules.ANY
    table = rules.RuleTable(
        ("g0", "g1"),
        (("a", 1.0, (1,), (2,)), ("b", 2.0, (3,), (4,))),
        (
            (1, ANY, ANY, ANY, 2, 3, 1, (0.5, 0.1, 0.0, 0.0, 0.0, 0.0)),
            (ANY, 1, 2, 1, 0, 65535, 0, (0.0, 0.0, 0.25, 0.125, 0.0625, 0.0)),
            (ANY, ANY, ANY, ANY, 0, 65535, 0, (0.1, 0.0, 0.0, 0.0, 0.0, 0.5)),
        ),
        ((3, ANY, 1, ANY, 1), (ANY, 2, ANY, 0, 1)),
    )
    assert table.select(1, 0, (0, 0, 2, 0), 3, 9) == (1, pytest.approx(0.8))
    assert table.select(1, 0, (0, 0, 4, 0), 3, 9)[0] == 0  # seg beyond the range
    b, phase = table.select(2, 1, (2, 1, 1, 2), 0, 9)
    assert (b, phase) == (0, pytest.approx(0.5 + 0.125 + 0.0625))
    assert table.select(2, 1, (2, 0, 1, 2), 0, 9)[1] == pytest.approx(0.1)  # side 0: no match
    assert table.select(2, 0, (0, 0, 0, 0), 4, 8)[1] == pytest.approx(0.35)
    assert table.select(2, 0, (0, 0, 0, 0), 4, 0)[1] == pytest.approx(0.1)  # total unknown
    assert table.select(1, 0, (0, 0, 2, 0), -30, 9)[1] == pytest.approx((0.5 - 3.0) % 1.0)
    assert table.gait_for(4, 3, 2, 1, 0) == 4  # a built-in verdict wins
    assert table.gait_for(0, 3, 2, 1, 0) == 1
    assert table.gait_for(0, 5, 2, 1, 0) == 1  # the second shape: links 2, spines 0
    assert table.gait_for(0, 5, 2, 1, 1) == 0
    assert table.gait_for(0, 3, 5, 2, 1) == 0  # three modules, but two lateral links
    assert rules.RuleTable((), (), ()).select(1, 0, (0, 0, 0, 0), 0, 1) is None
    hold = rules.hold_table(("hold",))
    assert hold.select(3, 2, (1, 1, 5, 5), 7, 9) == (0, 0.0)
    assert hold.behaviours == (("hold", 1.0, (127,), (127,)),)


@pytest.mark.parametrize(
    "counts,gait",
    [
        ((1, 0, 0, 0, 0, 0), shape.G_CATERPILLAR),
        ((5, 4, 0, 0, 0, 0), shape.G_CATERPILLAR),
        ((5, 5, 0, 0, 0, 0), shape.G_ROLLING),
        ((5, 3, 0, 0, 0, 0), shape.G_HOLD),
        ((3, 2, 2, 0, 1, 1), shape.G_BUTTERFLY),
        ((6, 5, 4, 0, 2, 1), shape.G_FOUR),
        ((9, 8, 6, 0, 3, 1), shape.G_SIX),
        ((12, 11, 8, 0, 4, 1), shape.G_LEGGED),
        ((6, 5, 4, 1, 2, 1), shape.G_HOLD),  # a module with one lateral link
        ((6, 6, 4, 0, 2, 1), shape.G_HOLD),  # not a tree
        ((6, 5, 4, 0, 0, 0), shape.G_HOLD),  # laterals without a spine module
        ((6, 5, 4, 0, 2, 2), shape.G_HOLD),  # the spine in two pieces
    ],
)
def test_the_verdict_of_the_counts(counts, gait):
    assert shape.verdict(*counts) == gait


def test_own_counts_and_roles_along_the_links():
    L, R, F, B = ports.L, ports.R, ports.F, ports.B
    assert shape.own_counts(1 << B, False) == (0, 0, 0, 0)
    assert shape.own_counts(1 << L | 1 << B, False) == (1, 1, 0, 0)
    assert shape.own_counts(1 << L | 1 << R, False) == (2, 0, 1, 1)
    assert shape.own_counts(1 << L | 1 << R | 1 << B, True) == (2, 0, 1, 0)
    assert shape.is_spine(1 << L | 1 << R) and not shape.is_spine(1 << L | 1 << F)
    spine = (shape.ROLE_SPINE, 0, 0, 0)
    assert shape.role_from_child(spine, L) == (shape.ROLE_LEG, 0, 1, 0)
    assert shape.role_from_child(spine, R) == (shape.ROLE_LEG, 1, 1, 0)
    assert shape.role_from_child(spine, F) == (shape.ROLE_END, 1, 1, 0)
    assert shape.role_from_child(spine, B) == (shape.ROLE_END, 0, 1, 0)
    assert shape.role_from_child((shape.ROLE_LEG, 1, 2, 0), F) == (shape.ROLE_LEG, 1, 3, 0)
    assert shape.role_from_child((shape.ROLE_NONE, 1, 2, 0), F) == (0, 0, 0, 0)
    assert shape.role_from_parent((shape.ROLE_SPINE, 0, 0, 2), F, 1) == (1, 0, 0, 3)
    assert shape.role_from_parent((shape.ROLE_SPINE, 0, 0, 2), B, 1) == (1, 0, 0, 1)
    assert shape.role_from_parent((shape.ROLE_LEG, 1, 1, 2), F, 1) == (1, 0, 0, 2)
    assert shape.role_from_parent((shape.ROLE_SPINE, 0, 0, 2), L, 0) == (2, 0, 1, 2)
    assert shape.role_from_parent((shape.ROLE_SPINE, 0, 0, 2), R, 0) == (2, 1, 1, 2)
    assert shape.role_from_parent((shape.ROLE_SPINE, 0, 0, 2), F, 0) == (3, 1, 1, 2)
    assert shape.role_from_parent((shape.ROLE_SPINE, 0, 0, 2), B, 0) == (3, 0, 1, 2)
    assert shape.role_from_parent((shape.ROLE_LEG, 0, 1, 2), F, 0) == (2, 0, 2, 2)
    assert shape.role_from_parent((shape.ROLE_LEG, 0, 2, 2), B, 0) == (2, 0, 1, 2)
    # a tail runs outwards through b: towards the spine is through its f
    assert shape.role_from_parent((shape.ROLE_END, 0, 2, 1), F, 0) == (3, 0, 1, 1)
    assert shape.role_from_parent((shape.ROLE_END, 0, 1, 1), B, 0) == (3, 0, 2, 1)
    assert shape.role_from_parent((shape.ROLE_NONE, 0, 0, 0), F, 0) == (0, 0, 0, 0)
    assert [shape.axial_step(c) for c in (B, L, R, F)] == [-1, 0, 0, 1]


def test_the_index_coefficient_adds_index_times_its_share_of_a_cycle():
    ANY = rules.ANY
    table = rules.RuleTable(
        ("g0",), (("a", 1.0, (1,), (2,)),), ((ANY, ANY, ANY, ANY, 0, 9, 0, (0, 0, 0.25, 0, 0, 0)),)
    )
    for index in (1, 3, -1):
        _, phase = table.select(1, 0, (0, 0, 0, index), 0, 9)
        assert phase == pytest.approx((0.25 * index) % 1.0)


def test_an_unknown_task_is_refused_by_name():
    with pytest.raises(
        ValueError, match=r"unknown task 'fly' \(expected move, stop or reconfigure\)"
    ):
        tasks.task_code("fly")


def test_a_task_given_is_noted_with_its_code_and_priority():
    from conro.core.actions import NOTE
    from conro.core.controller import Controller

    ctl = Controller(1, LinkParams())
    ctl.start(0.0)
    acts = ctl.on_task(0.5, tasks.make_task("move", 2))
    assert acts[0] == (NOTE, "task", (tasks.task_code("move"), 2))


def test_frames_of_a_kind_nobody_knows_are_counted_as_bad_and_noted():
    from conro.core.actions import NOTE
    from conro.core.controller import Controller

    ctl = Controller(1, LinkParams())
    ctl.start(0.0)
    for seq in (0, 1, 0):  # three new frames (alternating tags) of an unknown kind
        acts = ctl.on_frame(1.0 + seq, ports.F, wire.encode_frame(12, seq, b"zz", 1, 400))
        assert (NOTE, "bad_frame", ports.F) in acts
    assert ctl.bad_frames == 3 and ctl.received == 3


def test_the_controller_keeps_each_joints_position_apart():
    from conro.core.controller import Controller

    ctl = Controller(1, LinkParams())
    out = []
    ctl.move_joint(joints.PITCH, 40, out)
    assert (ctl.pitch, ctl.yaw) == (40, joints.STEP_STRAIGHT)
    ctl.move_joint(joints.YAW, 200, out)
    assert (ctl.pitch, ctl.yaw) == (40, 200)
    ctl.move_joint(joints.PITCH, 40, out)  # already there: no action
    assert len(out) == 2


def test_the_busy_mask_has_a_bit_for_each_connector_in_a_handshake():
    from conro.core.link import Link

    for states in (
        (1, 0, 0, 0),
        (0, 1, 0, 0),
        (0, 0, 1, 0),
        (0, 0, 0, 1),
        (0, 1, 1, 1),
        (1, 1, 1, 1),
    ):
        link = Link(None, LinkParams(), (4, 5, 6, 7), rng.Rng(1))
        for c, busy in enumerate(states):
            link.set_field(c, 2 if busy else 0)  # any state but IDLE is busy
        assert link.busy_mask() == sum(1 << c for c, busy in enumerate(states) if busy)


def test_a_frame_without_payload_fresh_bit_or_signature_defaults_to_none_of_them():
    assert wire.encode_frame(5, 1) == wire.encode_frame(5, 1, b"", 0, 0)
    assert wire.decode_frame(wire.encode_frame(5, 1)) == (5, 1, 0, 0, b"")


def test_the_generator_seeds_with_zero_by_default():
    a, b = rng.Rng(), rng.Rng(0)
    assert [a.next32() for _ in range(4)] == [b.next32() for _ in range(4)]


def test_an_unknown_connector_letter_is_refused_by_name():
    with pytest.raises(ValueError, match=r"unknown connector 'x' \(expected one of b, l, r, f\)"):
        ports.index("x")


def test_bad_link_parameters_say_what_is_wrong_and_the_lead_defaults_to_two_seconds():
    with pytest.raises(ValueError, match=r"loss must be in \[0, 1\)"):
        LinkParams(loss=1.0)
    assert LinkParams().max_lead == 2.0
    assert LinkParams(baud=1).baud == 1  # slow, but a link


def test_a_modules_pulse_code_is_drawn_first_from_its_seed_in_1_to_16383():
    from conro.core.controller import Controller

    for seed in range(1, 40):
        code = Controller(seed, LinkParams()).prober.sigs[0] >> 2
        assert code == 1 + rng.Rng(seed).next32() % 16383


def test_no_pulse_leaves_a_connector_whose_link_is_mid_handshake():
    from conro.core.actions import PROBE
    from conro.core.controller import Controller
    from conro.core.registry import TICK_KEY

    ctl = Controller(1, LinkParams())
    ctl.start(0.0)
    ctl.send_message(0.1, ports.F, 2, b"x", [])  # F raises its line: a handshake begins
    acts = ctl.on_timer(LinkParams().tick, TICK_KEY)
    ((mask, _),) = [(a, b) for op, a, b in acts if op == PROBE]
    assert mask == 0b1111 & ~(1 << ports.F)


def test_a_spine_index_saturates_just_beyond_the_16_bit_range():
    key = (1, 2, 3, 4)
    for index, sent in ((32767, 32767), (32768, 32767), (-32768, -32768), (-32769, -32768)):
        start = messages.encode_start(1, key, 6, 4, 3, 4, (1, 0, 0, index), 0, 0.0)
        assert messages.decode_start(start)[6][3] == sent, index


def test_a_task_is_of_priority_0_unless_given_and_a_bad_priority_is_named():
    assert tasks.make_task("move") == tasks.make_task("move", 0) == (tasks.task_code("move"), 0)
    too_high = tasks.PRIORITY_MAX + 1
    with pytest.raises(ValueError, match=rf"^task priority {too_high} out of range$"):
        tasks.make_task("move", too_high)


def _unsettled():
    from conro.core.controller import Controller

    ctl = Controller(1, LinkParams())
    ctl.start(0.0)
    return ctl


def test_of_two_tasks_before_settling_at_one_priority_the_later_waits():
    from conro.core.actions import NOTE

    ctl = _unsettled()
    first, later = tasks.make_task("move", 1), tasks.make_task("stop", 1)
    ctl.on_task(0.1, first)
    acts = ctl.on_task(0.2, later)
    assert (NOTE, "outranked", first) in acts and ctl.pending == later


def test_notes_name_a_plan_task_by_its_code_and_priority_only():
    from conro.core.actions import NOTE
    from conro.core.plan import DO_DOCK

    ctl = _unsettled()
    plan_task = tasks.make_task("reconfigure", 0) + ((((), 0, DO_DOCK),), tasks.task_code("move"))
    acts = ctl.on_task(0.1, plan_task)
    assert acts[0] == (NOTE, "task", (tasks.task_code("reconfigure"), 0))
    acts = ctl.on_task(0.2, tasks.make_task("move", 1))
    assert (NOTE, "outranked", (tasks.task_code("reconfigure"), 0)) in acts


def test_a_reconfigure_task_without_steps_starts_no_plan():
    from conro.core.actions import NOTE
    from conro.core.controller import Controller
    from conro.core.registry import TICK_KEY

    ctl = Controller(1, LinkParams())
    ctl.start(0.0)
    ctl.on_timer(LinkParams().tick, TICK_KEY)
    ctl.on_timer(2 * LinkParams().tick, TICK_KEY)  # settled, alone
    acts = ctl.on_task(1.0, tasks.make_task("reconfigure", 0) + ((), tasks.task_code("move")))
    assert not [a for op, a, b in acts if op == NOTE and a.startswith("plan")]
    assert ctl.plan is None


def test_the_tunables_default_to_the_values_docs_protocol_md_gives():
    import re
    from pathlib import Path

    doc = (Path(__file__).resolve().parent.parent / "docs" / "protocol.md").read_text()
    rows = re.findall(r"^\| `(\w+)` \| ([0-9.]+) \|", doc, re.M)
    p = LinkParams()
    assert len(rows) == len(LinkParams.__slots__) - 2  # all but the derived tick and bit
    for name, value in rows:
        assert getattr(p, name) == float(value), name
    assert LinkParams(t2=0.001).t2 == 0.001
    with pytest.raises(ValueError, match=r"^link timing parameters must be positive$"):
        LinkParams(t2=0.0)
    with pytest.raises(ValueError, match=r"^loss must be in \[0, 1\)$"):
        LinkParams(loss=1.0)


def test_errors_of_the_core_say_exactly_what_is_wrong():
    with pytest.raises(
        ValueError, match=r"^unknown task 'fly' \(expected move, stop or reconfigure\)$"
    ):
        tasks.task_code("fly")
    with pytest.raises(ValueError, match=r"^unknown connector 'x' \(expected one of b, l, r, f\)$"):
        ports.index("x")
    too_long = bytes(wire.MAX_FRAME)
    with pytest.raises(ValueError, match=r"^frame of \d+ bytes exceeds MAX_FRAME$"):
        wire.encode_frame(5, 0, too_long)
    for letter in "blrf":
        assert ports.NAMES[ports.index(letter)] == letter
    for bad in ("", "bl", "q"):
        with pytest.raises(ValueError):
            ports.index(bad)


def test_a_task_given_before_settling_is_taken_up_at_the_settling_tick():
    from conro.core.actions import NOTE
    from conro.core.registry import TICK_KEY

    ctl = _unsettled()
    task = tasks.make_task("move", 1)
    ctl.on_task(0.1, task)
    assert ctl.pending == task and ctl.neg is None
    acts = ctl.on_timer(LinkParams().tick, TICK_KEY)
    acts += ctl.on_timer(2 * LinkParams().tick, TICK_KEY)
    assert ctl.pending is None
    assert [b for op, a, b in acts if op == NOTE and a == "initiate"] == [task]
    assert ctl.neg.task == task[0] and ctl.neg.total == 1  # alone: agreed at once


def test_a_task_waiting_at_the_priority_of_a_tree_heard_is_taken_up_before_it():
    """At the settling tick a waiting task of the heard tree's priority goes first (its
    new generation wins), so the heard tree is never joined: no EXPLORE of it leaves."""
    from conro.core.controller import Controller
    from conro.core.messages import decode_explore
    from conro.core.ports import B, F
    from conro.core.registry import K_EXPLORE, TICK_KEY

    p = LinkParams()
    ctl = Controller(1, p)
    sig = 4 * 77
    for c in (F, B):
        ctl.on_probe(0.0, c, sig + c)
    ctl.start(0.0)
    task = tasks.make_task("move", 1)
    ctl.on_task(0.1, task)
    heard = (1, 5, 3, 77)  # the same priority, an older generation
    ctl._neg().on_explore(0.1, F, task[0], heard, B, [])
    for c in (F, B):
        ctl.on_probe(p.tick, c, sig + c)
    ctl.on_timer(p.tick, TICK_KEY)
    assert ctl.prober.settled and ctl.neg.parent == -1
    assert ctl.neg.key[:3] == (1, 6, 4)
    explores = {
        c: [decode_explore(m)[1] for k, m in ctl.link.queue[c] if k == K_EXPLORE] for c in (F, B)
    }
    assert explores == {F: [ctl.neg.key], B: [ctl.neg.key]}

"""What a big robot's memory relies on (docs/performance.md section 10), pinned: a run that
needs no geometry does not import numpy, a controller lets go of its actions, decoded
values many modules hold are one object, a folded module's prober drops its cached
actions and makes the same ones again, and the fast path of parse_link agrees with its
checks on any text."""

import subprocess
import sys
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from conro.core import messages
from conro.core.controller import Controller
from conro.core.params import LinkParams
from conro.core.probing import Prober
from conro.core.registry import timer_key
from conro.model import ConfigurationError
from conro.model.links import parse_link
from conro.scenario import run_scenario
from conro.sim.build import make_world

ROOT = Path(__file__).resolve().parent.parent

CHILD = """
import sys
from conro.cli.main import main
code = main(["run", sys.argv[1], "--out", sys.argv[2]])
assert code == 0, code
geometry = ("numpy", "conro.plan.search", "conro.kinematics.fk")
print("IMPORTED", *(m for m in geometry if m in sys.modules))
"""


def test_a_big_robot_that_docks_senses_and_collides_with_nothing_imports_no_geometry(tmp_path):
    # Past COLLIDE_LIMIT modules (sim/kinematic.py) no joint motion is checked for collisions.
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        "name: quiet\nrobot: snake:80\nuntil: 4\n"
        "events:\n  - {at: 2, task: {module: m1, name: move}}\n"
    )
    got = subprocess.run(
        [sys.executable, "-c", CHILD, str(scenario), str(tmp_path / "r.json")],
        capture_output=True,
        text=True,
        check=True,
    )
    assert got.stdout.splitlines()[-1] == "IMPORTED"  # none of them


def test_a_scenario_with_a_loop_still_closes_it_through_the_planner():
    # The loop closer is imported on first use (scenario/run.py): once the world is built,
    # before any joint is commanded, the loop's joints are bent to close it (a straight
    # loop of 8, left open, would have them all at 0).
    built = []  # the joints' angles as the world is built (the run moves them after)
    run_scenario(
        ROOT / "scenarios" / "loop-roll.yaml", setup=lambda w: built.append(list(w.body.angles))
    )
    assert sum(1 for a in built[0] if abs(a) > 0.5) >= 4


def test_a_controller_keeps_no_list_of_actions_between_events():
    ctl = Controller(7, LinkParams())
    acts = ctl.start(0.0)
    assert acts and ctl._out is None
    for event in (
        lambda: ctl.on_line(0.01, 0, 1),
        lambda: ctl.on_frame(0.02, 0, b"\x00"),
        lambda: ctl.on_timer(0.03, timer_key(1, 0)),  # a link timer's
        lambda: ctl.on_task(0.04, (1, 0)),
        lambda: ctl.send(0.05, 1, b"x"),
        lambda: ctl.on_dock(0.06, 1, True),
        lambda: ctl.on_sense(0.07, 1, None),
    ):
        out = event()
        assert isinstance(out, list) and ctl._out is None


def test_equal_decoded_keys_roles_and_counts_are_one_object_and_unequal_ones_are_not():
    key = (3, 1, 2, 0xDEADBEEF)
    role = (1, 2, 3, 4)
    a = messages.decode_start(messages.encode_start(1, key, 1, 70000, 4, 2, role, 0, 0.5))
    b = messages.decode_start(messages.encode_start(1, key, 2, 70000, 5, 2, role, 0, 0.5))
    assert a[1] is b[1] and a[6] is b[6] and a[3] is b[3]
    assert a[1] == key and a[6] == role and a[3] == 70000
    other = messages.decode_explore(messages.encode_explore(1, (3, 1, 2, 5), 0))
    assert other[1] == (3, 1, 2, 5) and other[1] is not a[1]
    again = messages.decode_sync(messages.encode_sync(key))
    assert again[0] == key  # the last one decoded was another key: a new tuple, equal
    # every decoder hands out the shared key, the echo its role too
    counts = (3, 2, 1, 0, 0, 1)
    echo = messages.decode_echo(messages.encode_echo(key, 1, counts, 0, (1, 2, 3, 0)))
    assert echo[0] is again[0]
    echo2 = messages.decode_echo(messages.encode_echo(key, 2, counts, 0, (1, 2, 3, 0)))
    assert echo2[4] is echo[4] and echo2[4] == (1, 2, 3, 0)
    explore = messages.decode_explore(messages.encode_explore(1, key, 0))
    assert explore[1] is again[0]
    assert messages.decode_sync(messages.encode_sync(key))[0] is again[0]


def test_a_prober_that_rested_makes_the_same_tick_actions_again():
    p = LinkParams()
    pr = Prober(p, 77)
    first = pr.tick(0.0, 0)[1]
    assert pr.tick(p.tick, 0)[1] is first  # cached while the mask stays
    pr.rest()
    again = pr.tick(2 * p.tick, 0)[1]
    assert again == first and again is not first


NAME = st.text(alphabet=st.sampled_from("ab1_é .-\t"), min_size=0, max_size=4)
LETTER = st.sampled_from(["b", "l", "r", "f", "x", "", "bb"])


class _Text(str):
    """A str subclass: parse_link takes its checks' path, not the fast one."""


def _outcome(text):
    try:
        return parse_link(text)
    except ConfigurationError as e:
        return str(e)


@settings(max_examples=400, deadline=None)
@given(NAME, LETTER, NAME, LETTER)
def test_the_fast_path_of_parse_link_agrees_with_its_checks(m1, c1, m2, c2):
    text = f"{m1}.{c1}-{m2}.{c2}"
    fast, checked = _outcome(text), _outcome(_Text(text))
    assert fast == checked


def test_a_configurations_links_hold_its_module_names_and_intern_none():
    # A big robot's links share their ends' names with its module list (one string a
    # module, not three), without the interpreter's table of interned strings, which
    # never shrinks (model/configuration.py).
    from conro.model import Configuration

    names = ["".join(("m", str(k))) for k in (7001, 7002, 7003)]  # made, not literals
    cfg = Configuration(names, ["m7001.f-m7002.b", "m7002.l-m7003.b"])
    for link in cfg.iter_links():
        assert all(any(end is n for n in names) for end in (link[0], link[2]))
        # (interning a copy gives the name itself back only if the name was interned)
        assert not any(sys.intern("".join(list(end))) is end for end in (link[0], link[2]))


def test_a_folded_module_holds_no_cached_tick_actions():
    # The host folds a quiet module's ticks (sim/world.py) and tells its prober to rest.
    world = make_world("snake:20", seed=1)
    world.run(10.0)
    folded = [i for i in range(len(world.names)) if world.folded[i]]
    assert folded
    assert all(world.ctl[i].prober._cache is None for i in folded)
    awake = [i for i in range(len(world.names)) if not world.folded[i]]
    assert all(world.ctl[i].prober._cache is not None for i in awake)

"""Run a checked scenario in the simulator and gather the result file (SPEC section 9)."""

import os
from collections.abc import Callable, Collection, Iterable, Iterator
from typing import TYPE_CHECKING, Any, cast

from ..core.registry import kind_name
from ..core.rules import RuleTable
from ..model._bulk import gc_paused
from ..sim.build import link_ports
from ..sim.kinematic import KinematicBody
from ..sim.observer import Observer
from ..sim.world import World
from . import json_text
from .epochs import EpochLog, components, describe
from .load import Loaded, Source, load_scenario
from .schema import Expect

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

    from ..kinematics.frames import Dimensions, Transform
    from ..physics.model import ModuleModel
    from ..physics.video import Recorder
    from ..physics.world import PhysicsWorld

STEPS = 200  # progress reports per run


def _close_loop(
    mm: "Dimensions", links: list[tuple[int, int, int]], root: int, pose: "Transform"
) -> dict[int, tuple[float, ...]] | None:
    """The planner's loop closer (sim.kinematic.Closer), imported when a starting loop
    asks for it: the planner's geometry (numpy) is left out of the runs that need none."""
    from ..plan.search import loop_closer

    return loop_closer(mm, links, root, pose)


class Result:
    stills: "dict[float, npt.NDArray[np.uint8]]"  # video frames kept (run_scenario's stills)

    def __init__(
        self,
        loaded: Loaded,
        world: World,
        epochs: list[dict[str, Any]],
        checks: list[dict[str, Any]],
        physics: "ModuleModel | None" = None,
    ) -> None:
        self.loaded = loaded
        self.physics = physics  # the physics ModuleModel of the run, or None
        self.world = world
        self.epochs = epochs
        self.checks = checks

    @property
    def ok(self) -> bool:
        return all(c["ok"] for c in self.checks)

    def to_dict(self) -> dict[str, Any]:
        m = self.loaded.model
        kinds = self.world.frames_by_kind
        out: dict[str, Any] = {
            "scenario": m.name,
            "seed": m.seed,
            "until": m.until,
            "messages": {
                "total": sum(kinds.values()),
                "by_kind": {kind_name(k): kinds[k] for k in sorted(kinds)},
            },
            "epochs": self.epochs,
            # `seen` (what a failed check found) is for the command line, not the file
            "expect": [{k: v for k, v in c.items() if k != "seen"} for c in self.checks],
        }
        if self.physics is not None:
            out["physics"] = {
                "parameters": self.physics.values,
                "warnings": cast("PhysicsWorld", self.world).warnings(),  # a physics run's
            }
        return out

    def to_json(self) -> str:
        return "".join(self.json_chunks())

    def json_chunks(self) -> Iterator[str]:
        """to_json's text in pieces, for writing a big robot's result without holding it
        whole (json.dumps with an indent makes all the pieces first, then joins them):
        json.dumps(..., indent=2)'s text, its long lists a slice at a time (json_text.py)."""
        yield from json_text.chunks(self.to_dict())
        yield "\n"


def _schedule(world: World, loaded: Loaded) -> None:
    for at, _, kind, value in loaded.events:
        if kind == "task":
            module, task, _, _ = value  # a plan's `to:` is for people: docks find their own
            world.schedule(at, "task", (module, task))
        elif kind in ("attach", "detach"):
            world.schedule(at, kind, link_ports(value))
        elif kind == "add":
            world.schedule(at, "add", (value.module, [link_ports(x) for x in value.links]))
        else:  # remove, fail: a module name; loss: a probability
            world.schedule(at, kind, value)


def _caption(
    log: EpochLog, rules: RuleTable
) -> Callable[["PhysicsWorld", Iterable[Collection[int]]], list[str]]:
    """The video's caption: time and epoch, then each piece's modules and gait."""

    def caption(world: "PhysicsWorld", pieces: Iterable[Collection[int]]) -> list[str]:
        lines = [f"t = {world.t_phys:5.1f} s    epoch {len(log.epochs) + 1}"]
        for members in pieces:
            live = sorted((i for i in members if world.alive[i]), key=lambda i: world.names[i])
            names = [world.names[i] for i in sorted(members)]
            who = " ".join(names) if len(names) <= 6 else f"{names[0]} … {names[-1]}"
            got = describe(world, live, rules) if live else {"gait": "failed", "task": None}
            gait = got["gait"] or "agreeing"
            if got["task"] not in (None, "move"):
                gait = got["task"]
            lines.append(f"{who}: {gait}")
        return lines

    return caption


def _expectations(world: World, loaded: Loaded, checks: list[dict[str, Any]]) -> None:
    rules = loaded.rules
    for ex in loaded.model.expect:
        entry: dict[str, Any] = {"at": ex.at, "component": list(ex.component)}
        if ex.gait is not None:
            entry["gait"] = ex.gait
        if ex.task is not None:
            entry["task"] = ex.task
        entry["ok"] = False
        checks.append(entry)

        def look(w: World, t: float, ex: Expect = ex, entry: dict[str, Any] = entry) -> None:
            wanted = set(ex.component)
            found: list[dict[str, Any]] = []  # the components that hold any of the modules named
            for comp in components(w):
                names = [w.names[i] for i in comp]
                if wanted & set(names):
                    got = describe(w, comp, rules)
                    found.append({"modules": names, "gait": got["gait"], "task": got["task"]})
            entry["seen"] = found
            entry["ok"] = (
                len(found) == 1
                and set(found[0]["modules"]) == wanted
                and (ex.gait is None or found[0]["gait"] == ex.gait)
                and (ex.task is None or found[0]["task"] == ex.task)
            )

        world.schedule(ex.at, "call", look)


def _world(
    loaded: Loaded,
    trace: bool,
    physics: "ModuleModel | None",
    keep: "tuple[str, ...] | None" = None,
) -> World:
    robot = loaded.take_robot()
    notes = None if trace else (_KEPT if keep is None else keep)  # None: every kind
    kw: dict[str, Any] = dict(
        seed=loaded.model.seed,
        observer=Observer(frames=trace, notes=notes),
        rules=loaded.rules,
    )
    with gc_paused():  # a tuple a link: the collector would rescan the loaded robot
        links = [link_ports(link) for link in robot.iter_links()]
    modules = robot.modules
    # Let the Configuration go before the world is built (about 180 bytes a module of a
    # big robot): the world's objects then take the memory it leaves instead of more.
    del robot
    if physics is None:
        from ..physics.model import ModuleModel

        # the simulator's geometry: the module's dimensions, loops closed as the planner does
        mm = loaded.physics if loaded.physics is not None else ModuleModel()
        body = KinematicBody(mm, ir=loaded.infrared, close=_close_loop)
        return World(modules, links, loaded.params, body=body, **kw)
    from ..physics.world import PhysicsWorld

    extra = [value.module for _, _, kind, value in loaded.events if kind == "add"]
    return PhysicsWorld(
        modules,
        links,
        loaded.params,
        model=physics,
        extra=extra,
        infrared=loaded.infrared,
        **kw,
    )


def run_scenario(
    source: Loaded | Source,
    trace: bool = False,
    progress: Callable[[float, float], None] | None = None,
    physics: "bool | ModuleModel | None" = None,
    video: str | os.PathLike[str] | None = None,
    setup: Callable[[World], None] | None = None,
    stills: Iterable[float] = (),
    speed: float = 1.0,
    keep: Iterable[str] | None = None,
) -> Result:
    """Run a scenario (a path, a YAML string, a dict, or what load_scenario returned);
    returns its Result.

    Raises ScenarioError before anything runs if the scenario is not valid.
    progress: called as progress(simulated time, until) while the run goes on.
    physics: True (or a physics ModuleModel) runs on the MuJoCo backend and False on the
    simulator, whatever the file says; video: a .mp4 or .gif path to render the run to
    (implies physics).
    setup: called as setup(world) before the run, to schedule more (world.schedule).
    stills: simulated times whose video frames are kept in result.stills (arrays).
    speed: simulated seconds per second of video (1: real time; the caption says so).
    keep: the kinds of notes the observer keeps without a trace (default: those a reader
    of the result looks up, _KEPT below); a trace keeps every one.
    """
    loaded = source if isinstance(source, Loaded) else load_scenario(source)
    if physics is False:  # the simulator, whatever the file says
        if video is not None:
            raise ValueError("a video needs physics")
        physics = None
    elif physics is True or (physics is None and video is not None):
        physics = loaded.physics
        if physics is None:
            from ..physics.model import ModuleModel

            physics = ModuleModel()
    elif physics is None:
        physics = loaded.physics
    if video is not None:  # before the world imports mujoco, which reads MUJOCO_GL once
        from ..physics.gl import prefer_headless_gl

        prefer_headless_gl()
    world = _world(loaded, trace, physics, None if keep is None else tuple(keep))
    robot = loaded.model.robot
    log = EpochLog(world, loaded.rules, () if isinstance(robot, str) else robot.links)
    recorder: Recorder | None = None
    if video is not None:
        from ..physics.video import Recorder as VideoRecorder

        recorder = VideoRecorder(
            cast("PhysicsWorld", world),  # a video implies physics
            video,
            speed=speed,
            stills=stills,
            caption=_caption(log, loaded.rules),
        )
    _schedule(world, loaded)
    checks: list[dict[str, Any]] = []
    _expectations(world, loaded, checks)
    if setup is not None:
        setup(world)
    until = loaded.model.until
    try:
        for k in range(1, STEPS + 1):
            world.run(until * k / STEPS)
            if progress is not None:
                progress(world.engine.now, until)
        world.sync()  # what the fold left pending (sim/world.py), before anyone reads it
        with gc_paused():  # its records are many and acyclic (the world's are aged)
            epochs = log.finish(until)
    except BaseException:
        if recorder is not None:
            recorder.abandon()
        raise
    if recorder is not None:
        recorder.write()
    with gc_paused():
        result = Result(loaded, world, epochs, checks, physics)
    result.stills = {} if recorder is None else recorder.stills
    return result


# Without --trace, keep only the notes a reader of the result wants to look up.
_KEPT = (
    "task",
    "behaviour",
    "terminated",
    "topology",
    "absent",
    "gave_up",
    "outranked",
    "dock",
    "undock",
    "plan",
    "plan_done",
    "plan_failed",
    "plan_superseded",
    "motion",
    "guiding",
    "sensed",
    "blocked",
)

__all__ = ["Result", "run_scenario"]

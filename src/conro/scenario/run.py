"""Run a checked scenario in the simulator and gather the result file (SPEC section 9)."""

import json

from ..core.ports import index
from ..core.registry import kind_name
from ..plan.steps import Approach, Dock
from ..sim.build import link_ports
from ..sim.observer import Observer
from ..sim.world import World
from .epochs import EpochLog, components, describe
from .load import Loaded, load_scenario

STEPS = 200  # progress reports per run


class Result:
    def __init__(self, loaded, world, epochs, checks, physics=None):
        self.loaded = loaded
        self.physics = physics  # the physics ModuleModel of the run, or None
        self.world = world
        self.epochs = epochs
        self.checks = checks

    @property
    def ok(self):
        return all(c["ok"] for c in self.checks)

    def to_dict(self):
        m = self.loaded.model
        kinds = self.world.frames_by_kind
        out = {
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
                "warnings": self.world.warnings(),
            }
        return out

    def to_json(self):
        return json.dumps(self.to_dict(), indent=2) + "\n"


def _schedule(world, loaded):
    for at, _, kind, value in loaded.events:
        if kind == "task":
            module, task, _, steps = value
            if steps:
                world.schedule(at, "call", _contacts(steps))
            world.schedule(at, "task", (module, task))
        elif kind in ("attach", "detach"):
            world.schedule(at, kind, link_ports(value))
        elif kind == "add":
            world.schedule(at, "add", (value.module, [link_ports(x) for x in value.links]))
        else:  # remove, fail: a module name; loss: a probability
            world.schedule(at, kind, value)


def _contacts(steps):
    """Tell the world where each docking step's connector will find its partner.

    The simulator has no geometry yet: a plan's `to:` (resolved to module names when the
    scenario loaded) stands for the docking guidance that brings the two connectors
    together.  A host with geometry (physics) decides by the capture rule instead.
    """

    def register(world, t):
        for step in steps:
            if isinstance(step, (Dock, Approach)):
                world.contacts[(step.actor, index(step.connector))] = (
                    step.to.module,
                    index(step.to.connector),
                )

    return register


def _caption(log, rules):
    """The video's caption: time and epoch, then each piece's modules and gait."""

    def caption(world, pieces):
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


def _expectations(world, loaded, checks):
    rules = loaded.rules
    for ex in loaded.model.expect:
        entry = {"at": ex.at, "component": list(ex.component)}
        if ex.gait is not None:
            entry["gait"] = ex.gait
        if ex.task is not None:
            entry["task"] = ex.task
        entry["ok"] = False
        checks.append(entry)

        def look(w, t, ex=ex, entry=entry):
            wanted = set(ex.component)
            found = []  # the components that hold any of the modules named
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


def _world(loaded, trace, physics):
    robot = loaded.robot
    kw = dict(
        seed=loaded.model.seed,
        observer=Observer(frames=trace, notes=None if trace else _KEPT),
        rules=loaded.rules,
    )
    links = [link_ports(link) for link in robot.iter_links()]
    if physics is None:
        return World(robot.modules, links, loaded.params, **kw)
    from ..physics.world import PhysicsWorld

    extra = [value.module for _, _, kind, value in loaded.events if kind == "add"]
    return PhysicsWorld(robot.modules, links, loaded.params, model=physics, extra=extra, **kw)


def run_scenario(
    source, trace=False, progress=None, physics=None, video=None, setup=None, stills=()
):
    """Run a scenario (a path, a YAML string, a dict, or what load_scenario returned);
    returns its Result.

    Raises ScenarioError before anything runs if the scenario is not valid.
    progress: called as progress(simulated time, until) while the run goes on.
    physics: True (or a physics ModuleModel) runs on the MuJoCo backend and False on the
    simulator, whatever the file says; video: a .mp4 or .gif path to render the run to
    (implies physics).
    setup: called as setup(world) before the run, to schedule more (world.schedule).
    stills: simulated times whose video frames are kept in result.stills (arrays).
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
    world = _world(loaded, trace, physics)
    log = EpochLog(world, loaded.rules)
    recorder = None
    if video is not None:
        from ..physics.video import Recorder

        recorder = Recorder(world, video, stills=stills, caption=_caption(log, loaded.rules))
    _schedule(world, loaded)
    checks = []
    _expectations(world, loaded, checks)
    if setup is not None:
        setup(world)
    until = loaded.model.until
    try:
        for k in range(1, STEPS + 1):
            world.run(until * k / STEPS)
            if progress is not None:
                progress(world.engine.now, until)
        epochs = log.finish(until)
    except BaseException:
        if recorder is not None:
            recorder.abandon()
        raise
    if recorder is not None:
        recorder.write()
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
)

__all__ = ["Result", "run_scenario"]

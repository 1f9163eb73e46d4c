"""Read a scenario (a YAML or JSON file, a YAML string or a dict) and check it all before a run.

The pydantic models refuse unknown keys and wrong types; then the events are replayed, in
time order, on the configuration, so that a link that breaks the rules or an event on a
module that does not exist at that time is refused too.  Every refusal is one
ScenarioError naming the file, the key path and the reason.
"""

import json
import re
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn, cast

import yaml
from pydantic import ValidationError

from ..core.joints import deg_to_step
from ..core.params import LinkParams
from ..core.plan import DO_DOCK, DO_MOVE, DO_UNDOCK
from ..core.ports import index
from ..core.rules import RuleTable
from ..core.tasks import make_task, task_code
from ..kinematics.receiver import Infrared
from ..model import Configuration, ConfigurationError, configuration, parse_link
from ..model._bulk import gc_paused
from ..model.shapes import seeded
from ..plan.steps import Approach, Dock, Motion, Pose, Step, Target, Undock
from ..rules import RulesError, default_rules, load_rules
from ..rules.yaml_errors import safe_load, yaml_problem
from .errors import ScenarioError
from .schema import Moved, Robot, Scenario, Task

if TYPE_CHECKING:
    from ..physics.model import ModuleModel

DO = {"dock": DO_DOCK, "undock": DO_UNDOCK}

Source = str | Path | dict[str, Any]  # a path, a YAML text or the data itself
# (at, index in the file, kind, value): value as each kind of event has it (see Loaded)
Scheduled = tuple[float, int, str, Any]
CorePlan = tuple[Any, ...]  # core/plan.py: ((hops, connector, do) | (poses, over, MOVE), ...)


class Loaded:
    """A checked scenario, ready to run."""

    def __init__(
        self,
        where: str,
        base: Path,
        model: Scenario,
        robot: Configuration,
        params: LinkParams,
        rules: RuleTable,
        events: list[Scheduled],
        physics: "ModuleModel | None" = None,
        infrared: Infrared | None = None,
    ) -> None:
        self.where = where  # the file (or "<scenario>") for messages
        self.base = base  # the folder relative paths are taken from
        self.model = model
        self._robot: Configuration | None = robot  # the initial Configuration
        self.params = params
        self.rules = rules
        # [(at, index, kind, value)] in time order; a task's value is (module, core task,
        # its schema entry, its plan's steps as conro.plan.steps forms or None)
        self.events = events
        self.physics = physics  # a physics ModuleModel, or None for the simulator
        # the docking receivers' model, the same in both hosts
        self.infrared = infrared if infrared is not None else Infrared()

    @property
    def robot(self) -> Configuration:
        """The initial Configuration (built again from the file's robot if a run took it)."""
        if self._robot is None:
            self._robot = configuration(robot_spec(self.model))
        return self._robot

    def take_robot(self) -> Configuration:
        """The initial Configuration, handed over to a run's world, which keeps its own
        tables: a big robot's is then not held twice through the run (about 180 bytes a
        module: the slots, their lists and the links).  The next reader builds it again."""
        robot, self._robot = self.robot, None
        return robot


def _key_path(loc: Iterable[int | str]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _source(source: Source) -> tuple[str, Path, dict[str, Any]]:
    """(where, base folder, data) from a path, a YAML string or a dict."""
    if isinstance(source, dict):
        return "<scenario>", Path.cwd(), source
    if isinstance(source, Path) or (
        isinstance(source, str)
        and "\n" not in source
        and (source.endswith((".yaml", ".yml", ".json")) or Path(source).exists())
    ):
        path = Path(source)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as e:
            raise ScenarioError(str(path), "", f"cannot read the scenario: {e.strerror}") from None
        except UnicodeDecodeError as e:
            raise ScenarioError(
                str(path), "", f"not UTF-8 text (byte {e.start}: {e.reason})"
            ) from None
        where, base = str(path), path.parent
    elif isinstance(source, str):
        text, where, base = source, "<scenario>", Path.cwd()
    else:
        raise ScenarioError("<scenario>", "", "a scenario is a path, a YAML text or a dict")
    if where.lower().endswith(".json"):
        data = _json(where, text)
    else:
        try:
            data = safe_load(text)
        except yaml.YAMLError as e:
            raise ScenarioError(where, "", yaml_problem(e)) from None
        except (RecursionError, ValueError, OverflowError) as e:  # absurd nesting, bad scalars
            raise ScenarioError(
                where, "", f"not a readable YAML file ({type(e).__name__})"
            ) from None
    if not isinstance(data, dict):
        raise ScenarioError(where, "", "a scenario is a mapping (name:, robot:, until:, ...)")
    return where, base, data


def _refuse_constant(name: str) -> NoReturn:
    raise ValueError(f"{name} is not a number a scenario takes")


def _json(where: str, text: str) -> Any:
    """A .json scenario, read by the json module (the YAML parsers are many times slower
    on a big robot).  NaN and Infinity, which JSON itself does not have, are refused."""
    try:
        return json.loads(text, parse_constant=_refuse_constant)
    except json.JSONDecodeError as e:
        raise ScenarioError(
            where, "", f"not valid JSON at line {e.lineno}, column {e.colno}: {e.msg}"
        ) from None
    except (RecursionError, ValueError) as e:  # absurd nesting, NaN, huge integers
        raise ScenarioError(where, "", f"not a readable JSON file ({e})") from None


def load_scenario(source: Source) -> Loaded:
    with gc_paused():  # a big robot's file parses to millions of acyclic objects
        where, base, data = _source(source)
    try:
        if isinstance(data.get("robot"), dict):  # report the explicit form's own errors
            Robot.model_validate(data["robot"])
        model = Scenario.model_validate(data)
    except ValidationError as e:
        err = e.errors()[0]
        loc = [p for p in err["loc"] if p not in ("str", "Robot")]  # union branch names
        if e.title == "Robot":
            loc = ["robot", *loc]
        msg = err["msg"].removeprefix("Value error, ")
        raise ScenarioError(where, _key_path(loc), msg) from None
    physics = _physics(where, model.physics)
    try:
        robot = configuration(robot_spec(model))
    except ConfigurationError as e:
        raise ScenarioError(where, "robot", str(e)) from None
    given = {k: v for k, v in model.link.model_dump().items() if v is not None}
    try:
        params = LinkParams(**given)
    except ValueError as e:
        raise ScenarioError(where, "link", str(e)) from None
    rules = default_rules()
    if model.rules is not None:
        path = Path(model.rules)
        try:
            rules = load_rules(path if path.is_absolute() else base / path)
        except RulesError as e:
            raise ScenarioError(where, "rules", str(e)) from None
    events = _replay(where, model, robot, rules, physics or _module_model())
    known = set(robot.modules) | {e.add.module for e in model.events if e.add is not None}
    for i, ex in enumerate(model.expect):
        if ex.at > model.until:
            raise ScenarioError(where, f"expect[{i}].at", f"{ex.at} is after until {model.until}")
        for name in ex.component:
            if name not in known:
                raise ScenarioError(where, f"expect[{i}].component", f"no module {name!r}")
        if ex.task is not None and ex.task not in ("move", "stop", "reconfigure"):
            raise ScenarioError(where, f"expect[{i}].task", f"unknown task {ex.task!r}")
        if ex.gait is not None and ex.gait not in rules.gaits:
            raise ScenarioError(where, f"expect[{i}].gait", f"unknown gait {ex.gait!r}")
    given_ir = {k: v for k, v in model.infrared.model_dump().items() if v is not None}
    infrared = Infrared(**given_ir)
    return Loaded(where, base, model, robot, params, rules, events, physics, infrared)


def robot_spec(model: Scenario) -> Any:
    """The scenario's robot as conro.model.configuration takes it."""
    if isinstance(model.robot, str):
        # `tree:N` is drawn with the scenario's seed, so a sweep over seeds varies the tree.
        return seeded(model.robot, model.seed)
    return model.robot.model_dump()


def _module_model() -> "ModuleModel":
    from ..physics.model import ModuleModel

    return ModuleModel()


def _physics(where: str, given: bool | dict[str, float | str]) -> "ModuleModel | None":
    """The physics parameter table the scenario asks for (None: no physics)."""
    if given is False:
        return None
    from ..physics.model import DEFAULTS, PRESETS, ModuleModel

    overrides = {} if given is True else dict(given)
    preset = overrides.pop("preset", "conro")
    if preset not in PRESETS:
        raise ScenarioError(
            where, "physics.preset", f"unknown preset {preset!r} (known: {', '.join(PRESETS)})"
        )
    for key in overrides:
        if key not in DEFAULTS:
            known = ", ".join(sorted(DEFAULTS))
            raise ScenarioError(
                where, f"physics.{key}", f"unknown physics parameter (known: preset, {known})"
            )
    for key, value in overrides.items():
        if isinstance(value, str):
            raise ScenarioError(where, f"physics.{key}", "must be a number")
    try:
        # The values are checked together (a timestep and a control period agree or not
        # as a pair); ModuleModel names the first parameter it refuses.
        return ModuleModel.preset(preset, **cast(dict[str, float], overrides))
    except ValueError as e:
        bad = re.match(r"physics parameter '(\w+)'", str(e))
        key = f"physics.{bad.group(1)}" if bad else "physics"
        raise ScenarioError(where, key, str(e)) from None


def follow(cfg: Configuration, start: str, hops: Iterable[str]) -> str | None:
    """The module reached from `start` along connector letters `hops`, or None."""
    here = start
    for letter in hops:
        there = cfg.neighbours(here).get(letter)
        if there is None:
            return None
        here = there[0]
    return here


def _plan(
    where: str, key: str, cfg: Configuration, task: Task, mm: "ModuleModel"
) -> tuple[list[Step], Configuration]:
    """(steps, robot after them) of a task's hand-written plan: the steps as
    conro.plan.steps forms, each path followed on the robot as it is when the step leaves
    (`to:` paths on the robot as the task found it), every motion within the joint range."""
    start, now = cfg, cfg
    steps: list[Step] = []

    def actor(path: Sequence[str], at: str) -> str:
        there = follow(now, task.module, path)
        if there is None:
            raise ScenarioError(
                where, at, f"{path} leads nowhere from {task.module} when the step leaves"
            )
        return there

    assert task.plan is not None  # called for a task with a plan
    for k, step in enumerate(task.plan):
        at = f"{key}.plan[{k}]"
        if step.do is None:
            # a pose step has a path and a pose, as each module of a `together` step has
            moved = cast(list[Moved], [step] if step.pose is not None else step.together)
            poses: list[Pose] = []
            for j, m in enumerate(moved):
                mkey = at if step.pose is not None else f"{at}.together[{j}]"
                for joint in ("pitch", "yaw"):
                    deg = getattr(m.pose, joint)
                    if abs(deg) > mm.joint_range:
                        raise ScenarioError(
                            where,
                            f"{mkey}.pose.{joint}",
                            f"{deg:g} degrees is outside the joint range (±{mm.joint_range:g})",
                        )
                name = actor(m.path, mkey + ".path")
                if any(p.actor == name for p in poses):
                    raise ScenarioError(where, mkey + ".path", f"{name} is moved twice")
                poses.append(Pose(tuple(m.path), m.pose.pitch, m.pose.yaw, name))
            steps.append(Motion(tuple(poses), cast(float, step.over)))  # a motion has `over`
            continue
        # the schema: a dock, undock or approach step has its path and connector
        path, connector = cast(list[str], step.path), cast(str, step.connector)
        name = actor(path, at + ".path")
        if step.do == "undock":
            link = now.link_at(name, connector)
            if link is None:
                raise ScenarioError(where, at, f"{name}.{connector} is free when the step leaves")
            now = now.without_link(link)
            steps.append(Undock(tuple(path), connector, name))
            continue
        assert step.to is not None  # the schema: a dock or an approach has `to:`
        target = follow(start, task.module, step.to.path)
        if target is None:
            raise ScenarioError(
                where, at + ".to.path", f"{step.to.path} leads nowhere from {task.module}"
            )
        if (step.connector == "b") == (step.to.connector == "b"):
            raise ScenarioError(
                where, at, "a dock joins a male connector (l, r, f) and a back connector (b)"
            )
        male, female = (name, target) if step.connector != "b" else (target, name)
        letter = step.connector if step.connector != "b" else step.to.connector
        try:
            joined = now.with_link(f"{male}.{letter}-{female}.b")
        except ConfigurationError:
            joined = now  # a connector is taken: the dock fails when it runs, the plan ends
        if step.do == "approach" and target in now.component_of(name):
            raise ScenarioError(
                where, at, f"{name} and {target} are one piece: that is a dock, not an approach"
            )
        to = Target(target, step.to.connector, tuple(step.to.path))
        if step.do == "dock":
            steps.append(Dock(tuple(path), connector, to, name))
        else:
            steps.append(Approach(tuple(path), connector, to, name))
        now = joined
    return steps, now


def core_plan(steps: Iterable[Step]) -> CorePlan:
    """The controller's plan (core/plan.py): (hops, connector, do) of each dock, undock
    and approach (an approach goes as a guided dock: the moving piece's crawl is not
    carried yet), and ((hops, pitch step, yaw step), ...), over, MOVE) of each motion."""
    out: list[Any] = []
    for step in steps:
        if isinstance(step, Motion):
            poses = tuple(
                (
                    tuple(index(c) for c in p.path),
                    deg_to_step(p.pitch),
                    deg_to_step(p.yaw),
                )
                for p in step.poses
            )
            out.append((poses, step.over, DO_MOVE))
            continue
        do = DO_UNDOCK if isinstance(step, Undock) else DO_DOCK
        out.append((tuple(index(c) for c in step.path), index(step.connector), do))
    return tuple(out)


def _planned(
    where: str, key: str, cfg: Configuration, task: Task, mm: "ModuleModel"
) -> tuple[list[Step], Configuration]:
    """(steps, goal): the steps the planner finds from the robot of the task's time to its
    `to:` goal."""
    from ..plan import PlanError, plan

    assert task.to is not None  # called for a task with a goal
    spec = task.to if isinstance(task.to, str) else task.to.model_dump()
    try:
        goal = configuration(spec)
    except ConfigurationError as e:
        raise ScenarioError(where, key + ".to", str(e)) from None
    try:
        steps, _ = plan(cfg, goal, task.module, mm)
    except PlanError as e:
        raise ScenarioError(where, key + ".to", str(e)) from None
    return steps, goal


def _alive(
    where: str, cfg: Configuration, failed: set[str], name: str, key: str, at: float
) -> None:
    if name not in cfg:
        raise ScenarioError(where, key, f"no module {name!r} at time {at}")
    if name in failed:
        raise ScenarioError(where, key, f"module {name!r} has failed by time {at}")


def _replay(
    where: str, model: Scenario, robot: Configuration, rules: RuleTable, mm: "ModuleModel"
) -> list[Scheduled]:
    """Check each event against the configuration of its time; returns them in order.
    `mm`: the module model whose joint range and geometry plans are checked against."""
    order = sorted(range(len(model.events)), key=lambda i: model.events[i].at)
    cfg = robot
    failed: set[str] = set()
    out: list[Scheduled] = []
    for i in order:
        ev = model.events[i]
        kind = ev.kind
        key = f"events[{i}].{kind}"
        value = getattr(ev, kind)
        if ev.at > model.until:
            raise ScenarioError(where, f"events[{i}].at", f"{ev.at} is after until {model.until}")

        try:
            if kind == "task":
                _alive(where, cfg, failed, value.module, key + ".module", ev.at)
                task = make_task(value.name, value.priority)
                steps: list[Step] | None = None
                if value.plan:
                    # later events meet the robot as the plan leaves it
                    steps, cfg = _plan(where, key, cfg, value, mm)
                elif value.to is not None:
                    steps, cfg = _planned(where, key, cfg, value, mm)
                if steps is not None:
                    task = task + (core_plan(steps), task_code(value.then))
                out.append((ev.at, i, kind, (value.module, task, value, steps)))
                continue
            if kind == "detach":
                link = parse_link(value)
                if not cfg.has_link(link):
                    raise ScenarioError(where, key, f"no link {value!r} at time {ev.at}")
                cfg = cfg.without_link(link)
            elif kind == "attach":
                link = parse_link(value)
                for name in (link[0], link[2]):
                    _alive(where, cfg, failed, name, key, ev.at)
                cfg = cfg.with_link(link)
            elif kind == "remove":
                if value not in cfg:  # a failed module may be taken away too
                    raise ScenarioError(where, key, f"no module {value!r} at time {ev.at}")
                cfg = cfg.without_module(value)
                failed.discard(value)
            elif kind == "add":
                if value.module in cfg:
                    raise ScenarioError(where, key + ".module", f"module {value.module!r} exists")
                for text in value.links:
                    for name in parse_link(text).modules:
                        if name != value.module:
                            _alive(where, cfg, failed, name, key + ".links", ev.at)
                cfg = cfg.with_module(value.module, value.links)
            elif kind == "fail":
                _alive(where, cfg, failed, value, key, ev.at)
                failed.add(value)
        except ConfigurationError as e:
            raise ScenarioError(where, key, str(e)) from None
        out.append((ev.at, i, kind, value))
    return out

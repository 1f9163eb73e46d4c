"""The scenario file's schema (SPEC section 5), as pydantic models.

Unknown keys and wrong types are refused by the models; what needs the robot (a link that
breaks the rules, an event on a module that does not exist at that time) is checked by
load.py, which replays the events on the configuration.
"""

from typing import Literal, Self

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..core.tasks import PRIORITY_MAX, PRIORITY_MIN


class Strict(BaseModel):
    # a field's docstring is its description in `conro schema`
    model_config = ConfigDict(extra="forbid", strict=True, use_attribute_docstrings=True)


class Link(Strict):
    baud: float | None = Field(default=None, gt=0)
    """serial bit rate of a link (default 9600)"""
    t1: float | None = Field(default=None, gt=0)
    """s: the sender's wait for the receiver's High (default 0.05)"""
    t2: float | None = Field(default=None, gt=0)
    """s: the receiver's wait for data (default 0.05)"""
    t3: float | None = Field(default=None, ge=0)
    """s: preparation time before data (default 0.002)"""
    probe_period: float | None = Field(default=None, gt=0)
    """s: probing and monitoring period (default 0.5)"""
    loss: float | None = Field(default=None, ge=0, lt=1)
    """probability that a frame or a probing pulse is lost (default 0)"""
    drift_ppm: float | None = Field(default=None, ge=0, le=10000)
    """largest clock drift of a module, parts per million (default 100)"""


class Robot(Strict):
    modules: list[str]
    """the module names"""
    links: list[str] = []
    """links written "A.f-B.b": a male connector (l, r, f) to a back one (b)"""


Connector = Literal["b", "l", "r", "f"]


class Target(Strict):
    """Where a docking connector goes: a module by its path from the initiator, as the
    robot was when the task was given, and its connector."""

    path: list[Connector] = Field(default=[], max_length=16)
    """connector hops from the module given the task, on the robot as it was then"""
    connector: Connector
    """the connector (b, l, r or f)"""


class JointPose(Strict):
    """Joint angles in degrees from straight (within the joint range, ±65 by default)."""

    pitch: float = 0.0
    """degrees; positive lifts the front half"""
    yaw: float = 0.0
    """degrees; positive turns the front half to the left"""


class Moved(Strict):
    """One module of a `together` step."""

    path: list[Connector] = Field(default=[], max_length=16)
    """connector hops from the module given the task, on the robot as the step leaves"""
    pose: JointPose
    """where its joints go"""


STEP_FORMS = (
    "a step is {path, connector, do: undock}, {path, connector, do: dock|approach, to},"
    " {path, pose: {pitch, yaw}, over} or {together: [{path, pose}, ...], over}"
)


class Step(Strict):
    """One step of a reconfiguration plan (docs/scenarios.md)."""

    path: list[Connector] | None = Field(default=None, max_length=16)
    """connector hops from the module given the task, on the robot as the step leaves"""
    connector: Connector | None = None
    """the connector (b, l, r or f)"""
    do: Literal["undock", "dock", "approach"] | None = None
    """let go of the link on the connector, engage it (dock), or move the acting module's
    separate piece to the partner and engage it there (approach)"""
    to: Target | None = None
    """for a dock or an approach: the connector it docks to"""
    pose: JointPose | None = None
    """a joint motion of the module at `path`"""
    together: list[Moved] | None = Field(default=None, min_length=1, max_length=64)
    """joint motions of several modules at once"""
    over: float | None = Field(default=None, gt=0, le=600)
    """seconds a joint motion takes"""

    @model_validator(mode="after")
    def _one_form(self) -> Self:
        forms = [k for k in ("do", "pose", "together") if getattr(self, k) is not None]
        if len(forms) != 1:
            raise ValueError(STEP_FORMS)
        if self.do is not None:
            if self.connector is None or self.over is not None:
                raise ValueError(STEP_FORMS)
            if self.do == "undock" and self.to is not None:
                raise ValueError("an undock step has no `to:`")
            if self.do != "undock" and self.to is None:
                raise ValueError(f"a {self.do} step needs `to:` (the connector it docks to)")
        else:
            if self.over is None:
                raise ValueError("a joint motion needs `over:` (seconds)")
            if self.connector is not None or self.to is not None:
                raise ValueError(STEP_FORMS)
            if self.together is not None and self.path is not None:
                raise ValueError("a `together` step names its modules' paths inside")
        if self.path is None and self.together is None:
            self.path = []
        return self


Goal = str | Robot


class Task(Strict):
    module: str
    """the module that receives it"""
    name: Literal["move", "stop", "reconfigure"]
    """move (a gait that suits the shape), stop (hold) or reconfigure (a plan)"""
    priority: int = Field(default=0, ge=PRIORITY_MIN, le=PRIORITY_MAX)
    """the higher wins when tasks compete"""
    plan: list[Step] | None = Field(default=None, max_length=255)
    """reconfigure: the steps, in order"""
    to: Goal | None = None
    """reconfigure: the goal configuration instead of a plan (planned when the file loads)"""
    then: Literal["move", "stop"] | None = None
    """reconfigure: the task taken up when the plan is over (default move)"""

    @model_validator(mode="after")
    def _plan_only_for_reconfigure(self) -> Self:
        if self.name == "reconfigure" and not self.plan and self.to is None:
            raise ValueError("a reconfigure task needs a plan or a goal (`to:`)")
        if self.name == "reconfigure" and self.plan and self.to is not None:
            raise ValueError("a reconfigure task has a plan or a goal (`to:`), not both")
        if self.name != "reconfigure" and (
            self.plan is not None or self.then is not None or self.to is not None
        ):
            raise ValueError("only a reconfigure task has a plan, a goal and a `then`")
        if self.then is None and self.name == "reconfigure":
            self.then = "move"
        return self


class Add(Strict):
    module: str
    """the new module's name"""
    links: list[str] = []
    """links written "A.f-B.b": a male connector (l, r, f) to a back one (b)"""


EVENT_KINDS = ("task", "detach", "attach", "remove", "add", "fail", "loss")


class Event(Strict):
    at: float = Field(ge=0)
    """simulated seconds"""
    task: Task | None = None
    """a task appears at one module"""
    detach: str | None = None
    """an outside hand cuts this link"""
    attach: str | None = None
    """an outside hand joins this link"""
    remove: str | None = None
    """this module is taken away, with all its links"""
    add: Add | None = None
    """a new module joins, with these links"""
    fail: str | None = None
    """this module dies in place (stays linked, silent)"""
    loss: float | None = Field(default=None, ge=0, lt=1)
    """probability that a frame or a probing pulse is lost (default 0)"""

    @model_validator(mode="after")
    def _exactly_one(self) -> Self:
        given = [k for k in EVENT_KINDS if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                "an event has `at` and exactly one of "
                + ", ".join(EVENT_KINDS)
                + (f" (this one has {', '.join(given)})" if given else "")
            )
        return self

    @property
    def kind(self) -> str:
        return next(k for k in EVENT_KINDS if getattr(self, k) is not None)


class Expect(Strict):
    at: float = Field(ge=0)
    """simulated seconds"""
    component: list[str] = Field(min_length=1)
    """the modules of one component"""
    gait: str | None = None
    """the gait it must run"""
    task: str | None = None
    """the task it must have agreed on"""


class InfraredSensing(Strict):
    """The docking connectors' infrared emitters and receivers (kinematics/infrared.py);
    every key left out keeps its default.  Both hosts read the same model."""

    range: float | None = Field(default=None, gt=0, le=2)
    """metres at which the signal is gone (default 0.25)"""
    depth: float | None = Field(default=None, ge=0, le=0.05)
    """metres the emitter and receiver sit behind their faces (default 0.02)"""
    sharpness: float | None = Field(default=None, ge=0, le=20)
    """cone exponent at receiver and emitter: higher is narrower (default 2)"""
    noise: float | None = Field(default=None, ge=0, le=1)
    """relative gaussian noise on the strength (default 0.05)"""
    floor: int | None = Field(default=None, ge=0, le=255)
    """readings below this strength (0..255) are nothing (default 4)"""
    bearing_step: float | None = Field(default=None, gt=0, le=90)
    """degrees per coarse bearing step (default 10)"""
    bearing_steps: int | None = Field(default=None, ge=1, le=16)
    """at most this many bearing steps either way (default 3)"""
    bearing_noise: float | None = Field(default=None, ge=0, le=90)
    """degrees of gaussian noise on the bearing (default 2)"""
    loss: float | None = Field(default=None, ge=0, le=1)
    """probability that a reading is lost (default 0.05; 1: the receivers see nothing)"""


class Scenario(Strict):
    name: str = Field(min_length=1)
    """the scenario's name, written into the result"""
    seed: int = Field(default=0, ge=0)
    """same seed, same result, bit for bit"""
    robot: str | Robot
    """a shape (conro shapes) or {modules, links}"""
    link: Link = Link()
    """link timing and loss (section 4 defaults when left out)"""
    physics: bool | dict[str, float | str] = False  # true, or physics parameters to change
    """true runs the MuJoCo backend; or {preset: NAME} and physics parameters to change"""
    infrared: InfraredSensing = InfraredSensing()
    """the docking receivers' model: range, noise, loss (both hosts)"""
    rules: str | None = None
    """a decision-rule file that extends the defaults, relative to this file"""
    until: float = Field(gt=0)
    """simulated seconds to run"""
    events: list[Event] = []
    """what happens, in any order"""
    expect: list[Expect] = []
    """what `conro run --check` checks"""

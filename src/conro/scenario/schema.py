"""The scenario file's schema (SPEC section 5), as pydantic models.

Unknown keys and wrong types are refused by the models; what needs the robot (a link that
breaks the rules, an event on a module that does not exist at that time) is checked by
load.py, which replays the events on the configuration.
"""

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..core.tasks import PRIORITY_MAX, PRIORITY_MIN


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class Link(Strict):
    baud: float | None = Field(default=None, gt=0)
    t1: float | None = Field(default=None, gt=0)
    t2: float | None = Field(default=None, gt=0)
    t3: float | None = Field(default=None, ge=0)
    probe_period: float | None = Field(default=None, gt=0)
    loss: float | None = Field(default=None, ge=0, lt=1)
    drift_ppm: float | None = Field(default=None, ge=0, le=10000)


class Robot(Strict):
    modules: list[str]
    links: list[str] = []


Connector = Literal["b", "l", "r", "f"]


class Target(Strict):
    """Where a docking connector goes: a module by its path from the initiator, as the
    robot was when the task was given, and its connector."""

    path: list[Connector] = Field(default=[], max_length=16)
    connector: Connector


class Step(Strict):
    """One step of a reconfiguration plan (docs/scenarios.md)."""

    path: list[Connector] = Field(default=[], max_length=16)
    connector: Connector
    do: Literal["undock", "dock"]
    to: Target | None = None

    @model_validator(mode="after")
    def _target_for_docking(self):
        if self.do == "dock" and self.to is None:
            raise ValueError("a dock step needs `to:` (the connector it docks to)")
        if self.do == "undock" and self.to is not None:
            raise ValueError("an undock step has no `to:`")
        return self


class Task(Strict):
    module: str
    name: Literal["move", "stop", "reconfigure"]
    priority: int = Field(default=0, ge=PRIORITY_MIN, le=PRIORITY_MAX)
    plan: list[Step] | None = Field(default=None, max_length=255)
    then: Literal["move", "stop"] | None = None

    @model_validator(mode="after")
    def _plan_only_for_reconfigure(self):
        if self.name == "reconfigure" and not self.plan:
            raise ValueError("a reconfigure task needs a plan")
        if self.name != "reconfigure" and (self.plan is not None or self.then is not None):
            raise ValueError("only a reconfigure task has a plan and a `then`")
        if self.then is None and self.name == "reconfigure":
            self.then = "move"
        return self


class Add(Strict):
    module: str
    links: list[str] = []


EVENT_KINDS = ("task", "detach", "attach", "remove", "add", "fail", "loss")


class Event(Strict):
    at: float = Field(ge=0)
    task: Task | None = None
    detach: str | None = None
    attach: str | None = None
    remove: str | None = None
    add: Add | None = None
    fail: str | None = None
    loss: float | None = Field(default=None, ge=0, lt=1)

    @model_validator(mode="after")
    def _exactly_one(self):
        given = [k for k in EVENT_KINDS if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                "an event has `at` and exactly one of "
                + ", ".join(EVENT_KINDS)
                + (f" (this one has {', '.join(given)})" if given else "")
            )
        return self

    @property
    def kind(self):
        return next(k for k in EVENT_KINDS if getattr(self, k) is not None)


class Expect(Strict):
    at: float = Field(ge=0)
    component: list[str] = Field(min_length=1)
    gait: str | None = None
    task: str | None = None


class Scenario(Strict):
    name: str = Field(min_length=1)
    seed: int = Field(default=0, ge=0)
    robot: str | Robot
    link: Link = Link()
    physics: bool | dict[str, float] = False  # true, or physics parameters to change
    rules: str | None = None
    until: float = Field(gt=0)
    events: list[Event] = []
    expect: list[Expect] = []

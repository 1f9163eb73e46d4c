"""The schema of a rule file (pydantic): what a user may write, with precise errors.

    gaits: [name, ...]                       # extra gait names, beyond the built-in ones
    behaviours:                              # name -> one cycle of joint targets
      name: {period: s, pitch: [deg, ...], yaw: [deg, ...]}
    shapes:                                  # a gait for counts whose verdict is hold
      - {modules: n, links: n, lateral: n, spines: n, gait: name}   # omitted = any
    rules:                                   # first match wins; user rules come first
      - {task: move, gait: caterpillar, role: leg, side: left, seg: [1, 1],
         behaviour: name, phase: {base: 0, axial: -0.25, index: 0, side: 0, seg: 0,
         fraction: 0}}

Joint targets are degrees from straight, within the joints' range (±65°).
"""

from pydantic import BaseModel, ConfigDict, Field, field_validator

from ..core.joints import RANGE_DEG

LIMIT = RANGE_DEG / 2


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class Behaviour(Strict):
    period: float = Field(gt=0)
    pitch: list[float] = Field(min_length=1, max_length=64)
    yaw: list[float] = Field(min_length=1, max_length=64)

    @field_validator("pitch", "yaw")
    @classmethod
    def _in_range(cls, v: list[float]) -> list[float]:
        for x in v:
            if not -LIMIT <= x <= LIMIT:
                raise ValueError(f"joint target {x} outside ±{LIMIT:g} degrees")
        return v


class Phase(Strict):
    base: float = 0.0
    axial: float = 0.0
    index: float = 0.0
    side: float = 0.0
    seg: float = 0.0
    fraction: float = 0.0


class Rule(Strict):
    task: str = "any"
    gait: str = "any"
    role: str = "any"
    side: str = "any"
    seg: int | list[int] | None = None
    behaviour: str
    phase: Phase = Phase()


class Shape(Strict):
    modules: int | None = Field(default=None, ge=1)
    links: int | None = Field(default=None, ge=0)
    lateral: int | None = Field(default=None, ge=0)
    spines: int | None = Field(default=None, ge=0)
    gait: str


class RuleFile(Strict):
    gaits: list[str] = []
    behaviours: dict[str, Behaviour] = {}
    shapes: list[Shape] = []
    rules: list[Rule] = []

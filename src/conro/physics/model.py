"""The CONRO module as MuJoCo sees it: one table of parameters, documented in docs/physics.md.

A module is a back half (with the female connector `b`), a short link turned by the pitch
joint, and a front half turned by the yaw joint that carries the three male connectors
`l`, `r`, `f`.  Lengths in metres, masses in kilograms, angles in degrees, times in
seconds.  `ModuleModel(**overrides)` changes any entry; `ModuleModel.preset(name,
**overrides)` starts from a named set of PRESETS instead.

The defaults are CONRO-like, calibrated against the hardware's facts together (bench/
physics.py measures each): hobby servos of about 3 kg·cm that hold their position stiffly
and turn at about 200 degrees per second under load, strong enough that a snake of 6 to 8
modules drags itself over the floor into a ring and docks its own tail; a plastic shell
on the floor (friction 0.5); under them the default caterpillar (one wave in 8 s, the
hardware's slow tempo) makes about the 30 cm/min of the paper, and a ring of 8 stood on
its side rolls.
"""

from typing import Any, Self

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator
from pydantic_core import ErrorDetails


def _p(default: float) -> Any:
    """A positive number (an int is taken as a float; a bool or a string is refused)."""
    return Field(default, gt=0)


class ModuleModel(BaseModel):
    """The parameter table with overrides; refuses unknown names and non-positive values
    with a ValueError naming the parameter (one, the first wrong)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    # shape and mass (about 0.11 m and 0.11 kg in all)
    half_length: float = _p(0.048)  # each half is a box this long ...
    width: float = _p(0.054)  # ... this wide ...
    height: float = _p(0.044)  # ... and this tall
    joint_gap: float = _p(0.014)  # between the halves, where the pitch and yaw joints sit
    clearance: float = _p(0.002)  # each half's box is this much inside its connector faces
    half_mass: float = _p(0.05)
    link_mass: float = _p(0.01)
    # servos (hobby-servo like): position control with a torque limit and a top speed
    joint_range: float = _p(65.0)  # degrees either side of straight (steps 0..254 = -65..+65)
    servo_kp: float = _p(10.0)  # N·m per radian of error: full torque 1.7 degrees off
    servo_kv: float = _p(0.15)  # N·m·s per radian: the servo's own damping
    servo_torque: float = _p(0.3)  # N·m, about 3 kg·cm
    servo_speed: float = _p(200.0)  # degrees per second under load (0.3 s per 60 degrees)
    armature: float = _p(0.001)  # kg·m², the gearbox's reflected rotor inertia
    joint_damping: float = _p(0.005)
    # ground contact
    friction: float = _p(0.5)  # sliding friction, plastic module on floor
    # connectors and docking
    weld_soft: float = _p(0.1)  # solref time constant a weld starts with (gentle pull) ...
    weld_ramp: float = _p(1.0)  # ... stiffening to twice the timestep over this many seconds
    capture_distance: float = _p(0.03)  # a dock succeeds within this distance of a free partner ...
    capture_angle: float = _p(30.0)  # ... whose connector faces this one within this angle
    hand_gap: float = _p(0.01)  # an external attach brings the connectors this close, then welds
    # numerics
    timestep: float = _p(0.004)
    control_period: float = _p(0.008)  # controllers and physics meet this often (whole timesteps)
    sample_period: float = _p(0.25)  # centre-of-mass samples for paths

    def __init__(self, **overrides: float) -> None:
        try:
            super().__init__(**overrides)
        except ValidationError as e:  # pydantic's report is for developers: say it plainly
            # the first wrong one as given (a check of all: last)
            given: list[object] = list(overrides)

            def place(error: ErrorDetails) -> int:
                key = error["loc"][0] if error["loc"] else None
                return given.index(key) if key in given else len(given)

            raise ValueError(_plainly(min(e.errors(), key=place))) from None

    @model_validator(mode="after")
    def _whole_timesteps(self) -> Self:
        period, step = self.control_period, self.timestep
        ratio = period / step
        if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
            raise ValueError(
                "physics parameter 'control_period' must be a whole number of timesteps"
                f" ({period:g} s is {ratio:.3g} timesteps of {step:g} s)"
            )
        return self

    @classmethod
    def preset(cls, name: str, **overrides: float) -> "ModuleModel":
        if name not in PRESETS:
            raise ValueError(f"unknown physics preset {name!r} (known: {', '.join(PRESETS)})")
        return cls(**{**PRESETS[name], **overrides})

    @property
    def values(self) -> dict[str, float]:
        """The whole table, name to value, in DEFAULTS order (as a result file gives it)."""
        return self.model_dump()

    @property
    def substeps(self) -> int:
        """Physics steps per control period (a whole number: checked on creation)."""
        return round(self.control_period / self.timestep)

    @property
    def module_length(self) -> float:
        return 2 * self.half_length + self.joint_gap

    @property
    def module_mass(self) -> float:
        return 2 * self.half_mass + self.link_mass


def _plainly(error: ErrorDetails) -> str:
    """One pydantic error as the sentence a scenario's author reads."""
    if error["type"] == "extra_forbidden":
        return f"unknown physics parameter {error['loc'][0]!r}"
    if error["type"] == "value_error":  # a model validator's own sentence
        return str(error["ctx"]["error"])
    return f"physics parameter {error['loc'][0]!r} must be a positive number"


DEFAULTS: dict[str, float] = {
    name: field.default for name, field in ModuleModel.model_fields.items()
}

# Named sets a scenario selects with `physics: {preset: NAME}` (docs/physics.md).
PRESETS = {
    "conro": {},  # the defaults
    # the earlier defaults: bare hobby servos at full speed, soft position hold, a grippy
    # floor; everything moves faster (and a snake cannot drag itself into a ring)
    "fast": {"servo_speed": 350.0, "servo_kp": 2.0, "servo_kv": 0.03, "friction": 0.8},
}

__all__ = ["DEFAULTS", "PRESETS", "ModuleModel"]

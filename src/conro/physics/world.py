"""The physics host: the simulator's World with a MuJoCo body (body.py).

Controllers, link timing, probing and scenario events are the simulator's, unchanged, on
one clock: every control period the physics advances and then the events up to that
moment are handled.  `PhysicsWorld` only builds the body and gives its state the names
the callers know (`w.d`, `w.m`, `w.slot`, `w.t_phys`, ...).
"""

from collections.abc import Callable, Iterable

import mujoco
import numpy as np
import numpy.typing as npt

from ..core.params import LinkParams
from ..core.rules import RuleTable
from ..kinematics.frames import Vec
from ..kinematics.infrared import Infrared
from ..sim.observer import Observer
from ..sim.world import PortLink, World
from .body import MujocoBody
from .errors import PhysicsError
from .model import ModuleModel


class PhysicsWorld(World):
    body: MujocoBody
    # MuJoCo's step, not the events, is the cost here (and the loop runs once a control
    # period): every tick stays an event of its own.
    fold_quiet = False

    def __init__(
        self,
        modules: Iterable[str],
        links: Iterable[PortLink],
        params: LinkParams,
        seed: int = 0,
        observer: Observer | None = None,
        rules: RuleTable | None = None,
        model: ModuleModel | None = None,
        extra: Iterable[str] = (),
        boot_spread: float | None = None,
        infrared: Infrared | None = None,
    ) -> None:
        """As World, plus `model` (a ModuleModel), `extra`: names of modules that
        scenario events will add later (MuJoCo's model is built once, for all of them),
        and `infrared`: the docking receivers' model (its defaults when None)."""
        modules = list(modules)
        links = list(links)
        mm = model if model is not None else ModuleModel()
        body = MujocoBody(mm, modules, links, list(extra), infrared)
        super().__init__(modules, links, params, seed, observer, boot_spread, rules, body)

    def warnings(self) -> dict[str, int]:
        """{MuJoCo warning name: count} of every warning raised so far."""
        return self.body.warnings()

    def com(self, i: int) -> Vec:
        """Centre of mass of module number i (metres)."""
        return self.body.com(i)

    # -- the body's state, under the names callers use ----------------------------------
    @property
    def mm(self) -> ModuleModel:
        return self.body.mm

    @property
    def m(self) -> mujoco.MjModel:
        return self.body.m

    @property
    def d(self) -> mujoco.MjData:
        return self.body.d

    @property
    def slot(self) -> list[int]:
        """World module number -> physics slot."""
        return self.body.slot

    @property
    def back_id(self) -> npt.NDArray[np.int_]:
        return self.body.back_id

    @property
    def front_id(self) -> npt.NDArray[np.int_]:
        return self.body.front_id

    @property
    def weld_id(self) -> dict[tuple[int, int], int]:
        return self.body.weld_id

    @property
    def qadr(self) -> npt.NDArray[np.int_]:
        return self.body.qadr

    @property
    def target(self) -> npt.NDArray[np.float64]:
        """Servo targets (radians) by actuator."""
        return self.body.target

    @property
    def t_phys(self) -> float:
        return self.body.t_phys

    @property
    def steps(self) -> int:
        return self.body.steps

    @property
    def on_step(self) -> list[Callable[["PhysicsWorld"], None]]:
        """f(world) after every control period (video, probes)."""
        return self.body.on_step


__all__ = ["PhysicsError", "PhysicsWorld"]

"""The physics host's body (sim.body.Body): CONRO modules in MuJoCo.

What the modules do becomes physical:

* JOINT sets a servo's target; the servo turns towards it at most at its top speed;
* a link is a weld between the male connector's front half and the partner's back half,
  on exactly while the link is present to probing (the world's link table);
* a DOCK succeeds only if a free partner connector is within the capture distance and
  angle; the weld then starts soft and stiffens, so that it pulls the connectors together;
* an `attach` from the scenario is a hand: it lifts the smaller piece next to the other's
  connector (a `hand_gap` apart), and the weld pulls it home the same way (hand.py);
* `remove` takes the module away from the floor, `fail` leaves its servos limp.

Time: every control period the physics advances and then the world's events up to that
moment are handled (`run`).
"""

import math
import random
from collections.abc import Callable, Collection
from typing import TYPE_CHECKING, Any, cast

import mujoco
import numpy as np

from ..core.joints import step_to_deg
from ..core.ports import B
from ..core.rng import derive_seed
from ..kinematics.capture import dock_partner
from ..kinematics.frames import ConnectorPose, Vec
from ..kinematics.infrared import Infrared, sense
from ..sim.body import How
from ..sim.kinematic import IR_SALT, free_partners
from ..sim.world import PortLink, World
from .errors import PhysicsError
from .geometry import connector_at, connector_frame, layout, mate_pose, standing_rings, yaw_quat
from .hand import bring_together, set_down
from .mjcf import body, build_spec, front, park_position, weld
from .model import ModuleModel
from .motion import Motion

if TYPE_CHECKING:
    from .world import PhysicsWorld

_UNSTABLE = (
    int(mujoco.mjtWarning.mjWARN_BADQACC),
    int(mujoco.mjtWarning.mjWARN_BADQVEL),
    int(mujoco.mjtWarning.mjWARN_BADQPOS),
)


class MujocoBody:
    def __init__(
        self,
        mm: ModuleModel,
        modules: list[str],
        links: list[PortLink],
        extra: list[str],
        ir: Infrared | None = None,
    ) -> None:
        """The MuJoCo model of the starting robot `modules`/`links` (laid out and its loops
        stood up as rings) and of `extra`, the modules scenario events will add later
        (MuJoCo's model is built once, for all of them)."""
        self.mm = mm
        every = modules + [m for m in dict.fromkeys(extra) if m not in modules]
        self.slot_of = {name: k for k, name in enumerate(every)}
        self._poses = poses = layout(mm, modules, links)
        self._rings, self._ring_pitch = standing_rings(mm, modules, links, poses)
        self.m = m = build_spec(mm, [poses.get(name) for name in every], len(every)).compile()
        self.d = mujoco.MjData(m)
        n = len(every)
        self.back_id = np.array([m.body(body(k)).id for k in range(n)])
        self.front_id = np.array([m.body(front(k)).id for k in range(n)])
        self.weld_id = {(k, c): m.equality(weld(k, c)).id for k in range(n) for c in (1, 2, 3)}
        self.qadr = np.array([m.jnt_qposadr[m.body_jntadr[b]] for b in self.back_id])
        self.vadr = np.array([m.jnt_dofadr[m.body_jntadr[b]] for b in self.back_id])
        self.target = np.zeros(m.nu)  # servo targets (radians), rate-limited into ctrl
        self.stiff = 2 * mm.timestep
        self.ramps: dict[int, float] = {}  # weld id -> when it was switched on, while it stiffens
        self.slot: list[int] = []  # world module number -> physics slot
        self.t_phys = 0.0
        self.steps = 0  # control periods done
        # f(world) after every control period (video, probes)
        self.on_step: list[Callable[[PhysicsWorld], None]] = []
        # True: the servos are driven from outside (a test's), JOINT actions are ignored
        self.external_joints = False
        # Each servo's zero as built, off its nominal (radians): none by default; a
        # benchmark draws calibration errors (physics/perturb.py) that guidance must absorb.
        self.zero_error = np.zeros(m.nu)
        self._speed = math.radians(mm.servo_speed) * mm.control_period
        self._diff = np.zeros(m.nu)  # the rate limiter's work array (run)
        # the unstable warnings' counters, live views of d.warning (run reads them)
        self._unstable = [self.d.warning[w] for w in _UNSTABLE]
        self.motion_log = Motion(self)
        self.ir = ir if ir is not None else Infrared()  # the docking receivers (infrared.py)
        self._stand_rings()

    def _stand_rings(self) -> None:
        """Put the starting robot's loops up as rings, their servos holding the bend."""
        d = self.d
        for name, (pos, rot) in self._rings.items():
            k = self.slot_of[name]
            a = self.qadr[k]
            d.qpos[a : a + 3] = pos
            quat = np.zeros(4)
            mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rot).ravel())
            d.qpos[a + 3 : a + 7] = quat
            d.qpos[self.m.joint(body(k) + "p").qposadr[0]] = self._ring_pitch[name]
            self.target[2 * k] = d.ctrl[2 * k] = self._ring_pitch[name]

    # -- the host interface: building ----------------------------------------------------
    def bind(self, world: World) -> None:
        self.world = world
        self.rng = random.Random(derive_seed(world.seed, IR_SALT))  # infrared noise

    def built(self) -> None:
        mujoco.mj_forward(self.m, self.d)
        self.motion_log.sample(0.0)

    def new_module(self, i: int, name: str, start: bool) -> None:
        k = self.slot_of.get(name)
        if k is None:
            raise ValueError(f"module {name} was not declared to the physics host (extra=)")
        self.slot.append(k)
        if not start:  # a module added (perhaps again): fresh servos, straight
            self._servos(k, on=True)
            self.target[2 * k : 2 * k + 2] = 0.0
            self.d.ctrl[2 * k : 2 * k + 2] = 0.0
            for joint in ("p", "y"):
                j = self.m.joint(body(k) + joint)
                self.d.qpos[j.qposadr[0]] = 0.0
                self.d.qvel[j.dofadr[0]] = 0.0
            self._beside(i)

    def _servos(self, k: int, on: bool) -> None:
        """Servos of physics slot k: holding (position control) or limp (damping only)."""
        for a in (2 * k, 2 * k + 1):
            self.m.actuator_gainprm[a, 0] = self.mm.servo_kp if on else 0.0
            self.m.actuator_biasprm[a, 1] = -self.mm.servo_kp if on else 0.0

    def _beside(self, i: int) -> None:
        """Set a module being added (number i, not yet in the world's arrays) on the floor
        beside the robot (its links, if any, then bring it to its partner by hand)."""
        w = self.world
        k = self.slot[i]
        live = [self.slot[j] for j in range(len(w.names)) if w.present[j] and j != i]
        pts = self.d.xpos[self.back_id[live]] if live else np.zeros((1, 3))
        x, y = float(pts[:, 0].mean()), float(pts[:, 1].max()) + 3 * self.mm.module_length
        set_down(self, k, (x, y, self.mm.height / 2))
        mujoco.mj_kinematics(self.m, self.d)

    # -- links and welds -----------------------------------------------------------------
    def attach(self, male: int, female: int, how: How) -> None:
        """Weld; a hand's link first brings the two pieces together.  The starting robot's
        links are welded stiff where the layout put the connectors together; one that
        closes a loop spans a gap, so it starts soft and pulls the loop shut."""
        i, c, j = male >> 2, male & 3, female >> 2
        if how == "hand":
            bring_together(self, i, c, j)
        soft = True
        if how == "start":
            a, b = self.world.names[i], self.world.names[j]
            stood = a in self._rings and b in self._rings
            soft = not stood and self._gap_in_layout(a, c, b, female & 3) > 1e-3
        self._weld_on(i, c, j, soft=soft)

    def detach(self, male: int, female: int) -> None:
        w = self.weld_id[(self.slot[male >> 2], male & 3)]
        self.d.eq_active[w] = 0
        self.ramps.pop(w, None)

    def _gap_in_layout(self, a: str, ca: int, b: str, cb: int) -> float:
        return float(
            np.linalg.norm(
                connector_at(self.mm, self._poses[a], ca)
                - connector_at(self.mm, self._poses[b], cb)
            )
        )

    def _weld_on(self, i: int, c: int, j: int, soft: bool) -> None:
        """Weld connector c (male) of module i to the back of module j."""
        w = self.weld_id[(self.slot[i], c)]
        m = self.m
        pos, yaw = mate_pose(self.mm, c)
        m.eq_obj2id[w] = self.back_id[self.slot[j]]
        data = m.eq_data[w]
        data[:] = 0.0
        data[3:6] = pos
        data[6:10] = yaw_quat(yaw)
        data[10] = 1.0  # torque scale
        if soft:
            m.eq_solref[w] = (self.mm.weld_soft, 1.0)
            self.ramps[w] = self.t_phys
        else:
            m.eq_solref[w] = (self.stiff, 1.0)
        self.d.eq_active[w] = 1

    def dock_partner(self, i: int, c: int) -> tuple[int, int] | None:
        """The nearest free connector that a DOCK on connector c of module i can capture
        (conro.kinematics.capture, the rule every host uses)."""
        mujoco.mj_kinematics(self.m, self.d)
        partners = free_partners(self.world, i, c, self.connector)
        return dock_partner(self.mm, c, self.connector(i, c), partners)

    def sense(self, i: int, c: int) -> tuple[int, int, int] | None:
        """What connector c of module i's infrared receiver senses (kinematics.infrared)."""
        mujoco.mj_kinematics(self.m, self.d)
        emitters = ((cj, pose) for _, cj, pose in free_partners(self.world, i, c, self.connector))
        got = sense(self.ir, c, self.connector(i, c), emitters, self.rng)
        return None if got is None else (got.strength, got.horizontal, got.vertical)

    def connector(self, i: int, c: int) -> ConnectorPose:
        """(point, outward normal, up) of connector c of module number i, from MuJoCo."""
        bid = (self.back_id if c == B else self.front_id)[self.slot[i]]
        point, normal = connector_frame(self.mm, c)
        mat = self.d.xmat[bid].reshape(3, 3)
        return self.d.xpos[bid] + mat @ point, mat @ normal, mat[:, 2].copy()

    # -- joints and scenario events ------------------------------------------------------
    def joint(self, i: int, t: float, joint: int, step: int) -> bool:
        if not self.external_joints:
            u = self.slot[i] * 2 + joint
            self.target[u] = math.radians(step_to_deg(step)) + self.zero_error[u]
        return True  # a servo stalls physically against what it meets, never refused

    def remove(self, i: int) -> None:
        k = self.slot[i]
        set_down(self, k, park_position(self.mm, k))

    def fail(self, i: int) -> None:
        self._servos(self.slot[i], on=False)

    # -- the clock -----------------------------------------------------------------------
    def run(self, until: float, events: Callable[[float], int]) -> int:
        """Advance physics and events together to the first control moment >= `until`.

        Events are handled in whole control periods, right after the physics reaches the
        period's end, so that the result does not depend on how a run is split into
        calls (events of a period are never handled before the physics has got there).

        One control period is written out in the loop (it runs 125 times a simulated
        second): with a method call for each part and new arrays for the servos, what
        it did besides mj_step was about 15 % of a walking snake:10's time, now 7 %
        (bench/physics.py).  What can change between periods (targets, welds, hooks,
        the servos' gains) is read every period."""
        n = 0
        mm = self.mm
        period = mm.control_period
        m, d = self.m, self.d
        ctrl, diff, speed = d.ctrl, self._diff, self._speed
        substeps = mm.substeps
        step = mujoco.mj_step
        subtract, maximum, minimum = np.subtract, np.maximum, np.minimum
        motion = self.motion_log
        unstable = self._unstable
        while self.steps * period < until - 1e-9:
            # the servos turn towards their targets at most at their top speed (as
            # ctrl += clip(target - ctrl, -speed, speed), without a new array)
            subtract(self.target, ctrl, out=diff)
            maximum(diff, -speed, out=diff)
            minimum(diff, speed, out=diff)
            ctrl += diff
            if self.ramps:
                self._stiffen()
            step(m, d, substeps)
            self.steps += 1
            t = self.t_phys = self.steps * period  # a whole number of timesteps
            motion.tick(t)
            if self.on_step:
                world = cast("PhysicsWorld", self.world)
                for hook in self.on_step:
                    hook(world)
            if unstable[0].number or unstable[1].number or unstable[2].number:
                self._check()
            n += events(t)
        return n

    def _stiffen(self) -> None:
        """Welds switched on lately stiffen from weld_soft to twice the timestep."""
        m, mm = self.m, self.mm
        for w, t0 in list(self.ramps.items()):
            f = (self.t_phys - t0) / mm.weld_ramp
            if f >= 1.0:
                m.eq_solref[w, 0] = self.stiff
                del self.ramps[w]
            else:
                m.eq_solref[w, 0] = mm.weld_soft * (self.stiff / mm.weld_soft) ** f

    def _check(self) -> None:
        """Stop at the first sign of unstable physics (MuJoCo would quietly reset)."""
        bad = self.d.warning
        for w in _UNSTABLE:
            if bad[w].number:
                raise PhysicsError(
                    f"the physics became unstable ({mujoco.mjtWarning(w).name}) at"
                    f" t = {self.t_phys:.3f} s; try a smaller timestep"
                )

    # -- results -------------------------------------------------------------------------
    def motion(
        self, comp: Collection[int], start: float, end: float, converged_at: float | None
    ) -> dict[str, Any]:
        return self.motion_log.fields(comp, start, end, converged_at)

    def warnings(self) -> dict[str, int]:
        """{MuJoCo warning name: count} of every warning raised so far."""
        out = {}
        for k, w in enumerate(self.d.warning):
            if w.number:
                out[mujoco.mjtWarning(k).name] = int(w.number)
        return out

    def com(self, i: int) -> Vec:
        """Centre of mass of module number i (metres)."""
        return self.d.subtree_com[self.back_id[self.slot[i]]].copy()


__all__ = ["MujocoBody"]

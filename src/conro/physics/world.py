"""The physics host: the simulator's World, with bodies.

Controllers, link timing, probing and scenario events are the simulator's, unchanged, on
one clock: every control period the physics advances and then the events up to that
moment are handled.  What the modules do becomes physical:

* JOINT sets a servo's target; the servo turns towards it at most at its top speed;
* a link is a weld between the male connector's front half and the partner's back half,
  on exactly while the link is present to probing (the world's link table);
* a DOCK succeeds only if a free partner connector is within the capture distance and
  angle; the weld then starts soft and stiffens, so that it pulls the connectors together;
* an `attach` from the scenario is a hand: it lifts the smaller piece next to the other's
  connector (a `hand_gap` apart), and the weld pulls it home the same way;
* `remove` takes the module away from the floor, `fail` leaves its servos limp.
"""

import math
from collections.abc import Callable, Collection, Iterable, Iterator, Sequence
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from ..core.joints import step_to_deg
from ..core.params import LinkParams
from ..core.ports import B
from ..core.rules import RuleTable
from ..kinematics.capture import dock_partner
from ..kinematics.frames import ConnectorPose, Vec
from ..sim.observer import Observer
from ..sim.world import PortLink, World
from .errors import PhysicsError
from .geometry import (
    connector_at,
    connector_frame,
    layout,
    mate_pose,
    rot_z,
    standing_rings,
    yaw_quat,
)
from .mjcf import body, build_spec, front, park_position, weld
from .model import ModuleModel
from .motion import Motion

_UNSTABLE = (
    int(mujoco.mjtWarning.mjWARN_BADQACC),
    int(mujoco.mjtWarning.mjWARN_BADQVEL),
    int(mujoco.mjtWarning.mjWARN_BADQPOS),
)


def _heading(xmat: npt.NDArray[np.float64]) -> float:
    return math.atan2(xmat[3], xmat[0])  # the body's x axis, seen from above


def _quat_mul(a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, a, b)
    return out


class PhysicsWorld(World):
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
    ) -> None:
        """As World, plus `model` (a ModuleModel) and `extra`: names of modules that
        scenario events will add later (MuJoCo's model is built once, for all of them)."""
        self.mm = mm = model if model is not None else ModuleModel()
        modules = list(modules)
        links = list(links)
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
        self._speed = math.radians(mm.servo_speed) * mm.control_period
        self._building = True  # links of the starting robot: no hand, stiff welds
        self.motion_log = Motion(self)
        self._stand_rings()
        super().__init__(modules, links, params, seed, observer, boot_spread, rules)
        self._building = False
        mujoco.mj_forward(m, self.d)
        self.motion_log.sample(0.0)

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

    # -- modules and welds ---------------------------------------------------------------
    def _new_module(self, name: str, t: float) -> int:
        if name not in self.slot_of:
            raise ValueError(f"module {name} was not declared to the physics host (extra=)")
        i = super()._new_module(name, t)
        k = self.slot_of[name]
        self.slot.append(k)
        if not self._building:  # a module added (perhaps again): fresh servos, straight
            self._servos(k, on=True)
            self.target[2 * k : 2 * k + 2] = 0.0
            self.d.ctrl[2 * k : 2 * k + 2] = 0.0
            for joint in ("p", "y"):
                j = self.m.joint(body(k) + joint)
                self.d.qpos[j.qposadr[0]] = 0.0
                self.d.qvel[j.dofadr[0]] = 0.0
            self._beside(i)
        return i

    def _servos(self, k: int, on: bool) -> None:
        """Servos of physics slot k: holding (position control) or limp (damping only)."""
        for a in (2 * k, 2 * k + 1):
            self.m.actuator_gainprm[a, 0] = self.mm.servo_kp if on else 0.0
            self.m.actuator_biasprm[a, 1] = -self.mm.servo_kp if on else 0.0

    def _attach(self, a: str, ca: int, b: str, cb: int, hand: bool = True) -> None:
        """Link and weld; a scenario's attach (hand=True, after the start) first brings
        the two pieces together by hand."""
        pa, pb = self._port(a, ca), self._port(b, cb)
        if self.peer[pa] == pb:
            return
        if self.peer[pa] < 0 and self.peer[pb] < 0:
            male, female = (pa, pb) if ca != B else (pb, pa)
            if hand and not self._building:
                self._hand(male >> 2, male & 3, female >> 2)
            # Built links are welded stiff where the layout put the connectors together;
            # one that closes a loop spans a gap, so it starts soft and pulls the loop shut.
            stood = a in self._rings and b in self._rings
            soft = not self._building or (not stood and self._gap_in_layout(a, ca, b, cb) > 1e-3)
            self._weld_on(male >> 2, male & 3, female >> 2, soft=soft)
        super()._attach(a, ca, b, cb)

    def _detach_port(self, pa: int) -> None:
        pb = self.peer[pa]
        if pb >= 0:
            male = pa if pa & 3 != B else pb
            w = self.weld_id[(self.slot[male >> 2], male & 3)]
            self.d.eq_active[w] = 0
            self.ramps.pop(w, None)
        super()._detach_port(pa)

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

    def _hand(self, i: int, c: int, j: int) -> None:
        """Bring the piece of female module j and the piece of male module i together:
        the smaller piece (j's on a tie) is lifted over so that the two connectors face
        each other `hand_gap` apart, turned about the vertical only (a pitched partner
        is met at its height; the weld does the rest)."""
        d, mm = self.d, self.mm
        mujoco.mj_kinematics(self.m, d)
        pi, pj = self.piece(i), self.piece(j)
        if i in pj:
            return  # one piece already: the weld closes a loop
        pos, yaw = mate_pose(mm, c)
        _, normal = connector_frame(mm, c)
        gap = pos + normal * mm.hand_gap
        fi = self.front_id[self.slot[i]]
        bj = self.back_id[self.slot[j]]
        f_pos, f_mat = d.xpos[fi], d.xmat[fi].reshape(3, 3)
        b_pos = d.xpos[bj]
        if len(pj) <= len(pi):  # move j's piece: j's back goes to the mate pose on i
            moved, anchor = pj, bj
            want = f_pos + f_mat @ gap
            want_yaw = _heading(d.xmat[fi]) + yaw
        else:  # move i's piece: i's front goes where j's back wants it
            moved, anchor = pi, fi
            want_yaw = _heading(d.xmat[bj]) - yaw
            want = b_pos - rot_z(want_yaw) @ gap
        turn = want_yaw - _heading(d.xmat[anchor])
        rot = rot_z(turn)[:2, :2]
        pivot = d.xpos[anchor].copy()
        lift = max(0.0, want[2] - pivot[2])  # never into the floor
        q_turn = yaw_quat(turn)
        for k in moved:
            a = self.qadr[self.slot[k]]
            xy = d.qpos[a : a + 2]
            d.qpos[a : a + 2] = want[:2] + rot @ (xy - pivot[:2])
            d.qpos[a + 2] += lift
            d.qpos[a + 3 : a + 7] = _quat_mul(q_turn, d.qpos[a + 3 : a + 7])
            v = self.vadr[self.slot[k]]
            d.qvel[v : v + 6] = 0.0
        mujoco.mj_kinematics(self.m, d)
        mujoco.mj_comPos(self.m, d)
        self.motion_log.sample(self.t_phys)  # the next epoch starts from here

    def _dock_partner(self, i: int, c: int) -> tuple[int, int] | None:
        """The nearest free connector that a DOCK on connector c of module i can capture
        (conro.kinematics.capture, the rule every host uses)."""
        mujoco.mj_kinematics(self.m, self.d)

        def free() -> Iterator[tuple[tuple[int, int], int, ConnectorPose]]:
            for j in range(len(self.names)):
                if j == i or not (self.present[j] and self.alive[j]):
                    continue
                for cj in (1, 2, 3) if c == B else (B,):
                    if self.peer[j * 4 + cj] < 0:
                        yield (j, cj), cj, self._connector(j, cj)

        return dock_partner(self.mm, c, self._connector(i, c), free())

    def _connector(self, i: int, c: int) -> ConnectorPose:
        """(point, outward normal, up) of connector c of module number i, from MuJoCo."""
        bid = (self.back_id if c == B else self.front_id)[self.slot[i]]
        point, normal = connector_frame(self.mm, c)
        mat = self.d.xmat[bid].reshape(3, 3)
        return self.d.xpos[bid] + mat @ point, mat @ normal, mat[:, 2].copy()

    def _dock_link(self, a: str, ca: int, b: str, cb: int) -> None:
        self._attach(a, ca, b, cb, hand=False)  # a module's own dock: the weld pulls

    def _joint(self, i: int, t: float, joint: int, step: int) -> None:
        super()._joint(i, t, joint, step)
        self.target[self.slot[i] * 2 + joint] = math.radians(step_to_deg(step))

    def _apply(self, t: float, what: str, arg: Any) -> None:
        super()._apply(t, what, arg)
        if what == "remove":
            self._park(self.index[arg])
        elif what == "fail":
            self._servos(self.slot[self.index[arg]], on=False)

    def _beside(self, i: int) -> None:
        """Set a newly added module on the floor beside the robot (its links, if any,
        then bring it to its partner by hand)."""
        k = self.slot[i]
        live = [self.slot[j] for j in range(len(self.names)) if self.present[j] and j != i]
        pts = self.d.xpos[self.back_id[live]] if live else np.zeros((1, 3))
        x, y = float(pts[:, 0].mean()), float(pts[:, 1].max()) + 3 * self.mm.module_length
        self._set_down(k, (x, y, self.mm.height / 2))
        mujoco.mj_kinematics(self.m, self.d)

    def _park(self, i: int) -> None:
        k = self.slot[i]
        self._set_down(k, park_position(self.mm, k))

    def _set_down(self, k: int, position: Sequence[float]) -> None:
        """Put physics slot k's module at rest at `position`, upright, facing +x."""
        a, v = self.qadr[k], self.vadr[k]
        self.d.qpos[a : a + 7] = (*position, 1.0, 0.0, 0.0, 0.0)
        self.d.qvel[v : v + 6] = 0.0

    # -- the clock -----------------------------------------------------------------------
    def _physics_period(self) -> None:
        m, d, mm = self.m, self.d, self.mm
        ctrl = d.ctrl
        ctrl += np.clip(self.target - ctrl, -self._speed, self._speed)
        if self.ramps:
            for w, t0 in list(self.ramps.items()):
                f = (self.t_phys - t0) / mm.weld_ramp
                if f >= 1.0:
                    m.eq_solref[w, 0] = self.stiff
                    del self.ramps[w]
                else:
                    m.eq_solref[w, 0] = mm.weld_soft * (self.stiff / mm.weld_soft) ** f
        mujoco.mj_step(m, d, mm.substeps)
        self.steps += 1
        self.t_phys = self.steps * mm.control_period  # a whole number of timesteps
        self.motion_log.tick(self.t_phys)
        for hook in self.on_step:
            hook(self)

    def run(self, until: float) -> int:
        """Advance physics and events together to the first control moment >= `until`.

        Events are handled in whole control periods, right after the physics reaches the
        period's end, so that the result does not depend on how a run is split into
        calls (events of a period are never handled before the physics has got there)."""
        n = 0
        period = self.mm.control_period
        while self.steps * period < until - 1e-9:
            self._physics_period()
            self._check()
            n += super().run(self.t_phys)
        return n

    def _check(self) -> None:
        """Stop at the first sign of unstable physics (MuJoCo would quietly reset)."""
        bad = self.d.warning
        for w in _UNSTABLE:
            if bad[w].number:
                raise PhysicsError(
                    f"the physics became unstable ({mujoco.mjtWarning(w).name}) at"
                    f" t = {self.t_phys:.3f} s; try a smaller timestep"
                )

    def warnings(self) -> dict[str, int]:
        """{MuJoCo warning name: count} of every warning raised so far."""
        out = {}
        for k, w in enumerate(self.d.warning):
            if w.number:
                out[mujoco.mjtWarning(k).name] = int(w.number)
        return out

    def motion(
        self, comp: Collection[int], start: float, end: float, converged_at: float | None
    ) -> dict[str, Any]:
        return self.motion_log.fields(comp, start, end, converged_at)

    def com(self, i: int) -> Vec:
        """Centre of mass of module number i (metres)."""
        return self.d.subtree_com[self.back_id[self.slot[i]]].copy()


__all__ = ["PhysicsError", "PhysicsWorld"]

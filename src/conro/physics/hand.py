"""The hand of the physics host: it places modules, as a person setting up the robot would.

A scenario's attach brings two pieces together (the weld then pulls them home), an added
module is set down beside the robot and a removed one parked off the floor.
"""

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import mujoco
import numpy as np
import numpy.typing as npt

from .geometry import connector_frame, mate_pose, rot_z, yaw_quat

if TYPE_CHECKING:
    from .body import MujocoBody


def _heading(xmat: npt.NDArray[np.float64]) -> float:
    return math.atan2(xmat[3], xmat[0])  # the body's x axis, seen from above


def _quat_mul(a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, a, b)
    return out


def bring_together(b: "MujocoBody", i: int, c: int, j: int) -> None:
    """Bring the piece of female module j and the piece of male module i together:
    the smaller piece (j's on a tie) is lifted over so that the two connectors face
    each other `hand_gap` apart, turned about the vertical only (a pitched partner
    is met at its height; the weld does the rest)."""
    d, mm = b.d, b.mm
    mujoco.mj_kinematics(b.m, d)
    pi, pj = b.world.piece(i), b.world.piece(j)
    if i in pj:
        return  # one piece already: the weld closes a loop
    pos, yaw = mate_pose(mm, c)
    _, normal = connector_frame(mm, c)
    gap = pos + normal * mm.hand_gap
    fi = b.front_id[b.slot[i]]
    bj = b.back_id[b.slot[j]]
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
        a = b.qadr[b.slot[k]]
        xy = d.qpos[a : a + 2]
        d.qpos[a : a + 2] = want[:2] + rot @ (xy - pivot[:2])
        d.qpos[a + 2] += lift
        d.qpos[a + 3 : a + 7] = _quat_mul(q_turn, d.qpos[a + 3 : a + 7])
        v = b.vadr[b.slot[k]]
        d.qvel[v : v + 6] = 0.0
    mujoco.mj_kinematics(b.m, d)
    mujoco.mj_comPos(b.m, d)
    b.motion_log.sample(b.t_phys)  # the next epoch starts from here


def set_down(b: "MujocoBody", k: int, position: Sequence[float]) -> None:
    """Put physics slot k's module at rest at `position`, upright, facing +x."""
    a, v = b.qadr[k], b.vadr[k]
    b.d.qpos[a : a + 7] = (*position, 1.0, 0.0, 0.0, 0.0)
    b.d.qvel[v : v + 6] = 0.0


__all__ = ["bring_together", "set_down"]

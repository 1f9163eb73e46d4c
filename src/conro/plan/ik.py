"""Inverse kinematics: joint angles that close the loops of a piece (damped least squares).

Every loop link of the piece (those its spanning tree leaves out) wants the partner's
back frame exactly where the link puts it; the residual is position (metres) and
orientation (the gaps between the two frames' x and z axes, weighted by a length).  The
Jacobian is exact: a joint turns a known set of halves about its axis (plan.tree).
Joint limits are a box.
"""

import math
from collections.abc import Iterable, Mapping, Sequence

import numpy as np
import numpy.typing as npt

from ..kinematics.fk import Link, Poses, forward
from ..kinematics.frames import Dimensions, Transform, mate_transform
from .tree import Tree

Joint = tuple[str, int]  # (module, 0 pitch | 1 yaw)
Array = npt.NDArray[np.float64]

ROT_WEIGHT = 0.05  # metres per radian: an orientation error counts like this lever
STRAIGHTEN = 0.1  # per iteration, of the null-space pull towards straight
STALL = 30  # iterations without a tenth's progress while still a centimetre away: give up
FINISH = 40  # last iterations without the pull
PITCH_AXIS = np.array([0.0, -1.0, 0.0])
Z = np.array([0.0, 0.0, 1.0])


def residual(mm: Dimensions, poses: Poses, loops: Iterable[Link]) -> Array:
    out: list[Array] = []
    for a, c, b in loops:
        want = poses.front[a] @ mate_transform(mm, c)
        have = poses.back[b]
        out.append(have[:3, 3] - want[:3, 3])
        # orientation as the gap between the x and z axes: its derivative is exact
        out.append(ROT_WEIGHT * (have[:3, 0] - want[:3, 0]))
        out.append(ROT_WEIGHT * (have[:3, 2] - want[:3, 2]))
    return np.concatenate(out) if out else np.zeros(0)


def _cross(a: Array, b: Array) -> Array:
    """Row-wise cross product (numpy's cross is slow on small arrays)."""
    return np.stack(
        [
            a[:, 1] * b[..., 2] - a[:, 2] * b[..., 1],
            a[:, 2] * b[..., 0] - a[:, 0] * b[..., 2],
            a[:, 0] * b[..., 1] - a[:, 1] * b[..., 0],
        ],
        axis=1,
    )


def jacobian(mm: Dimensions, poses: Poses, tree: Tree, joints: Sequence[Joint]) -> Array:
    """d residual / d angle for `joints` [(module, 0 pitch | 1 yaw)]."""
    axes = np.array(
        [poses.back[m][:3, :3] @ PITCH_AXIS if j == 0 else poses.front[m][:3, 2] for m, j in joints]
    )
    origins = np.array([poses.front[m][:3, 3] for m, _ in joints])
    signs = np.array([tree.turned[m][0] for m, _ in joints])
    rows = []
    for a, c, b in tree.loops:
        want = poses.front[a] @ mate_transform(mm, c)
        have = poses.back[b]
        cols = np.zeros((len(joints), 9))
        for t, half, s in ((have, (b, "back"), 1.0), (want, (a, "front"), -1.0)):
            k = s * signs * np.array([half in tree.turned[m][1] for m, _ in joints])
            cols[:, :3] += k[:, None] * _cross(axes, t[:3, 3] - origins)
            cols[:, 3:6] += k[:, None] * ROT_WEIGHT * _cross(axes, t[:3, 0])
            cols[:, 6:] += k[:, None] * ROT_WEIGHT * _cross(axes, t[:3, 2])
        rows.append(cols.T)
    return np.vstack(rows)


def close_loops(
    mm: Dimensions,
    links: Iterable[Link],
    angles: Mapping[str, Sequence[float]],
    anchor: str,
    anchor_pose: Transform,
    movable: Iterable[Joint],
    iterations: int = 200,
    damping: float = 0.1,
) -> tuple[dict[str, tuple[float, ...]], Poses, float]:
    """Angles that close every loop of the piece of `anchor`, moving only `movable`
    [(module, 0 pitch | 1 yaw)] from `angles` {module: (pitch, yaw)}: returns (angles,
    poses, largest residual).  Besides closing, each step pulls the joints towards
    straight within what the loops leave free (the null space), so that the bends come
    out even and away from the limits."""
    tree = Tree(links, anchor)
    links = [x for x in links if x not in tree.loops]  # lay out on the tree's own links
    lim = math.radians(mm.joint_range)
    q = {m: list(angles.get(m, (0.0, 0.0))) for m in tree.order}
    joints = [(m, j) for m, j in movable if m in tree.modules]
    history: list[float] = []
    for it in range(iterations):
        poses = forward(mm, links, q, {anchor: anchor_pose})
        r = residual(mm, poses, tree.loops)
        if not len(r):
            break
        err = float(np.abs(r).max())
        history.append(err)
        if it >= STALL and err > 0.01 and err > 0.9 * history[-STALL]:
            break  # stuck far from closing (against the joint limits, most often)
        # straighten only near a closure, and never in the last iterations
        pull = STRAIGHTEN if err < 1e-3 and it < iterations - FINISH else 0.0
        if err < 2e-5 and (not pull or it >= iterations // 4 and err < 2e-6):
            break
        jac = jacobian(mm, poses, tree, joints)
        inv = jac.T @ np.linalg.inv(jac @ jac.T + damping**2 * np.eye(len(r)))
        now = np.array([q[m][j] for m, j in joints])
        step = inv @ -r - pull * (now - inv @ (jac @ now))
        biggest = float(np.abs(step).max())
        if biggest > 0.2:
            step *= 0.2 / biggest
        for (m, j), dq in zip(joints, step, strict=True):
            q[m][j] = min(lim, max(-lim, q[m][j] + dq))
    poses = forward(mm, links, q, {anchor: anchor_pose})
    r = residual(mm, poses, tree.loops)
    err = float(np.abs(r).max()) if len(r) else 0.0
    return {m: tuple(v) for m, v in q.items()}, poses, err


__all__ = ["close_loops", "jacobian", "residual"]

"""Whether a separated piece can move itself to a partner connector (a docking approach).

The model the planner plans with (the controller's approach behaviour does the rest
under IR guidance): the moving piece is a chain (every module on at most two links, no
loop), so that it can crawl; it straightens its joints and crawls flat on the floor; the
partner connector lies on the floor, facing sideways, upright.  The piece ends where the
dock puts it, and is slid back from there along its crawl (head on, along the docking
connector's normal, or driving by, along the acting module's axis) for two module
lengths: neither the end pose nor that last stretch may pass through the partner's piece.
"""

import math
from collections.abc import Collection, Iterable

import numpy as np

from ..kinematics.collide import collide_between, collisions
from ..kinematics.fk import Link, Poses, forward
from ..kinematics.frames import Transform, Vec, invert, joint_transform, mate_transform, transform
from ..physics.model import ModuleModel

SWEEP_STEP = 0.01  # metres between the checked poses of the last stretch


def is_chain(links: Iterable[Link], piece: Collection[str]) -> bool:
    degree = dict.fromkeys(piece, 0)
    for a, _, b in links:
        if a in degree:
            degree[a] += 1
            degree[b] += 1
    return max(degree.values()) <= 2 and sum(degree.values()) // 2 == len(piece) - 1


def placed(
    mm: ModuleModel,
    links: Iterable[Link],
    mover: Collection[str],
    actor: str,
    c: int,
    partner_pose: Transform,
) -> Poses:
    """Poses of the straightened mover with its connector c on the partner's connector.
    partner_pose: the world frame of the partner half that carries the other end (the
    partner's back frame if c is male, its front frame if c is the back connector)."""
    if c == 0:  # the actor's back goes on the partner's male connector: partner_pose is
        # the partner's front frame composed with that connector's mate already
        back = partner_pose
    else:  # the actor's connector c goes on the partner's back
        back = partner_pose @ invert(mate_transform(mm, c)) @ invert(joint_transform(mm, 0, 0))
    chain_links = [x for x in links if x[0] in mover and x[2] in mover]
    return forward(mm, chain_links, {}, {actor: back})


def feasible(
    mm: ModuleModel,
    links: Collection[Link],
    mover: Collection[str],
    actor: str,
    c: int,
    partner: tuple[str, int],
    poses: Poses,
) -> tuple[Poses, None] | tuple[None, str]:
    """The mover's end poses (a Poses over `mover`) if it can approach, else a reason."""
    if not is_chain(links, mover):
        return None, "the moving piece is not a chain, so it cannot crawl"
    p_module, p_connector = partner
    point, normal, up = poses.connector(p_module, p_connector)
    if abs(normal[2]) > 0.2 or up[2] < 0.95 or abs(point[2] - mm.height / 2) > 0.005:
        return None, f"{p_module}.{'blrf'[p_connector]} does not face sideways on the floor"
    if c == 0:
        target = poses.front[p_module] @ mate_transform(mm, p_connector)
    else:
        target = poses.back[p_module]
    end = placed(mm, links, mover, actor, c, target)
    others = [m for m in poses.back if m not in mover]
    merged = Poses(mm)
    merged.back = {**{m: poses.back[m] for m in others}, **end.back}
    merged.front = {**{m: poses.front[m] for m in others}, **end.front}
    if collisions(mm, end, mover) or collide_between(mm, merged, mover, others):
        return None, "the piece would end inside the partner's piece"
    _, own_normal, _ = end.connector(actor, c)
    axis = (end.back[actor] if c == 0 else end.front[actor])[:3, 0]
    for d in (own_normal, axis, -axis):
        d = np.array([d[0], d[1], 0.0])
        if np.linalg.norm(d) < 0.5:
            continue
        d /= np.linalg.norm(d)
        if _clear(mm, end, merged, mover, others, d):
            return end, None
    return None, "no straight crawl reaches the partner without passing through its piece"


def _clear(
    mm: ModuleModel, end: Poses, merged: Poses, mover: Collection[str], others: list[str], d: Vec
) -> bool:
    """Is the stretch behind the end pose (against direction d) free of the partner?"""
    steps = math.ceil(2 * mm.module_length / SWEEP_STEP)
    for k in range(1, steps + 1):
        shift = transform(pos=-d * k * SWEEP_STEP)
        moved = Poses(mm)
        moved.back = {**merged.back, **{m: shift @ end.back[m] for m in mover}}
        moved.front = {**merged.front, **{m: shift @ end.front[m] for m in mover}}
        if collide_between(mm, moved, mover, others, margin=-0.001):
            return False
    return True


__all__ = ["feasible", "is_chain"]

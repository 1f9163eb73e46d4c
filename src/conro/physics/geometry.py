"""The physics host's starting layout and MuJoCo's rotations, on the module frames of
conro.kinematics.frames (x from the back connector towards the front, y left, z up).
"""

import math
from collections.abc import Iterable, Iterator, Sequence
from typing import cast

import numpy as np
import numpy.typing as npt

from ..core.ports import B, F
from ..kinematics.frames import Vec, connector_frame, front_offset, mate_pose, rot_z
from ..model.graph import spanning_tree
from ..sim.world import PortLink
from .model import ModuleModel

FlatPose = tuple[Vec, float]  # (position, yaw) of a module lying flat, joints straight


def yaw_quat(yaw: float) -> npt.NDArray[np.float64]:
    """MuJoCo quaternion (w, x, y, z) of a turn by `yaw` radians about z."""
    return np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])


def connector_at(mm: ModuleModel, pose: FlatPose, c: int) -> Vec:
    """World point of connector c of a module lying at `pose` (position, yaw), joints straight."""
    pos, yaw = pose
    point, _ = connector_frame(mm, c)
    if c != B:
        point = point + front_offset(mm)
    return pos + rot_z(yaw) @ point


def layout(
    mm: ModuleModel, modules: Sequence[str], links: Iterable[PortLink]
) -> dict[str, FlatPose]:
    """Flat starting poses {module: (position, yaw)} of every module, joints straight.

    Each component is laid out along its links (breadth first) from its first module whose
    back connector is free (the head of a snake, the rear of a spine), pointing along +x;
    components sit side by side along y.  A link that closes a loop is left to its weld.
    `links` are (male module, connector, female module, back connector).
    """
    adj: dict[str, list[tuple[int, str, bool]]] = {m: [] for m in modules}
    for a, ca, b, _ in links:
        adj[a].append((ca, b, True))
        adj[b].append((ca, a, False))
    poses: dict[str, FlatPose] = {}
    y_next = 0.0
    z = mm.height / 2
    backed = {b for _, _, b, _ in links}
    for root in [m for m in modules if m not in backed] + list(modules):
        if root in poses:
            continue
        poses[root] = (np.array([0.0, 0.0, z]), 0.0)

        def edges(here: str) -> Iterator[tuple[tuple[int, bool], str]]:
            return (((c, male), other) for c, other, male in sorted(adj[here], key=lambda e: e[:2]))

        order, via = spanning_tree(root, edges)
        for other in order[1:]:
            here, (c, male) = cast(tuple[str, tuple[int, bool]], via[other])  # not the root
            pos, yaw = poses[here]
            off, turn = mate_pose(mm, c)
            off = front_offset(mm) + off
            if male:  # other hangs on our connector c
                poses[other] = (pos + rot_z(yaw) @ off, yaw + turn)
            else:  # we hang on other's connector c: invert the same transform
                oyaw = yaw - turn
                poses[other] = (pos - rot_z(oyaw) @ off, oyaw)
        # shift the component so that it starts beside the previous ones
        ys = [poses[m][0][1] for m in order]
        shift = y_next - min(ys)
        for m in order:
            p, yaw = poses[m]
            poses[m] = (p + np.array([0.0, shift, 0.0]), yaw)
        y_next = max(ys) + shift + 3 * mm.module_length
    return poses


def standing_rings(
    mm: ModuleModel,
    modules: Sequence[str],
    links: Sequence[PortLink],
    poses: dict[str, FlatPose],
) -> tuple[dict[str, tuple[Vec, npt.NDArray[np.float64]]], dict[str, float]]:
    """Pieces that are one loop of axial links (a `loop:N`), stood up as a ring on its
    side, as CONRO's ring stood to roll: every pitch joint at 360/N degrees (when the
    joints bend that far), the ring's first module on the floor where the flat layout put
    it.  Returns {module: (position, rotation 3x3)} and {module: pitch in radians}."""
    from ..kinematics.fk import forward
    from ..kinematics.frames import transform

    axial = [(a, c, b) for a, c, b, _ in links if c == F]
    nxt = {a: b for a, _, b in axial}
    placed: dict[str, tuple[Vec, npt.NDArray[np.float64]]] = {}
    pitch: dict[str, float] = {}
    for start in modules:
        if start in placed or start not in nxt:
            continue
        ring, here = [start], nxt[start]
        while here != start and here in nxt and len(ring) <= len(modules):
            ring.append(here)
            here = nxt[here]
        lateral = any(m in ring for a, c, b, _ in links if c != F for m in (a, b))
        bend = 2 * math.pi / len(ring)
        if here != start or lateral or math.degrees(bend) > mm.joint_range:
            continue
        pos, yaw = poses[start]
        root = transform(rot_z(yaw), pos)
        ring_links = [x for x in axial if x[0] in ring]
        laid = forward(mm, ring_links, {m: (bend, 0.0) for m in ring}, {start: root})
        for m in ring:
            placed[m] = (laid.back[m][:3, 3], laid.back[m][:3, :3])
            pitch[m] = bend
    return placed, pitch


__all__ = [
    "standing_rings",
    "connector_at",
    "connector_frame",
    "front_offset",
    "layout",
    "mate_pose",
    "rot_z",
    "yaw_quat",
]

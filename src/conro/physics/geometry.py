"""Where a module's connectors are, and where a docked neighbour's body must sit.

Frames: x points from the back connector towards the front, y to the left, z up.  The
back half's body frame is at the centre of the back half; the front half's frame is at
the joints.  A link `A.c-B.b` puts B's back connector on A's connector c, facing it:
B's x axis along c's outward normal, both z axes up.
"""

import math

import numpy as np

from ..core.ports import B, F, L, R


def front_offset(mm):
    """Front-half frame (at the joints) in the back-half frame, joints straight."""
    return np.array([mm.half_length / 2 + mm.joint_gap / 2, 0.0, 0.0])


def connector_frame(mm, c):
    """(point, outward normal) of connector c in its half's frame (b: back, others: front)."""
    hl, w = mm.half_length, mm.width
    reach = mm.joint_gap / 2
    if c == B:
        return np.array([-hl / 2, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0])
    if c == F:
        return np.array([reach + hl, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    if c == L:
        return np.array([reach + hl / 2, w / 2, 0.0]), np.array([0.0, 1.0, 0.0])
    if c == R:
        return np.array([reach + hl / 2, -w / 2, 0.0]), np.array([0.0, -1.0, 0.0])
    raise ValueError(f"no connector {c}")


MATE_YAW = {F: 0.0, L: math.pi / 2, R: -math.pi / 2}


def mate_pose(mm, c):
    """(position, yaw) of the docked module's back-half frame in this module's front frame."""
    point, normal = connector_frame(mm, c)
    return point + normal * (mm.half_length / 2), MATE_YAW[c]


def yaw_quat(yaw):
    """MuJoCo quaternion (w, x, y, z) of a turn by `yaw` radians about z."""
    return np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])


def rot_z(yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def connector_at(mm, pose, c):
    """World point of connector c of a module lying at `pose` (position, yaw), joints straight."""
    pos, yaw = pose
    point, _ = connector_frame(mm, c)
    if c != B:
        point = point + front_offset(mm)
    return pos + rot_z(yaw) @ point


def layout(mm, modules, links):
    """Flat starting poses {module: (position, yaw)} of every module, joints straight.

    Each component is laid out along its links (breadth first) from its first module whose
    back connector is free (the head of a snake, the rear of a spine), pointing along +x;
    components sit side by side along y.  A link that closes a loop is left to its weld.
    `links` are (male module, connector, female module, back connector).
    """
    adj = {m: [] for m in modules}
    for a, ca, b, _ in links:
        adj[a].append((ca, b, True))
        adj[b].append((ca, a, False))
    poses = {}
    y_next = 0.0
    z = mm.height / 2
    backed = {b for _, _, b, _ in links}
    for root in [m for m in modules if m not in backed] + list(modules):
        if root in poses:
            continue
        poses[root] = (np.array([0.0, 0.0, z]), 0.0)
        order = [root]
        for here in order:
            pos, yaw = poses[here]
            for c, other, male in sorted(adj[here], key=lambda e: (e[0], e[1])):
                if other in poses:
                    continue
                if male:  # other hangs on our connector c
                    off, turn = mate_pose(mm, c)
                    off = front_offset(mm) + off
                    poses[other] = (pos + rot_z(yaw) @ off, yaw + turn)
                else:  # we hang on other's connector c: invert the same transform
                    off, turn = mate_pose(mm, c)
                    off = front_offset(mm) + off
                    oyaw = yaw - turn
                    poses[other] = (pos - rot_z(oyaw) @ off, oyaw)
                order.append(other)
        # shift the component so that it starts beside the previous ones
        ys = [poses[m][0][1] for m in order]
        shift = y_next - min(ys)
        for m in order:
            p, yaw = poses[m]
            poses[m] = (p + np.array([0.0, shift, 0.0]), yaw)
        y_next = max(ys) + shift + 3 * mm.module_length
    return poses


__all__ = [
    "connector_at",
    "connector_frame",
    "front_offset",
    "layout",
    "mate_pose",
    "rot_z",
    "yaw_quat",
]

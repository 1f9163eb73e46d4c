"""Forward kinematics over the link graph: every module's pose from its joints and links.

A piece (a connected set of modules) is laid out breadth first from a root module whose
back-half frame is given, over a spanning tree of its links.  A link that closes a loop
is not used for the layout: its closure error (how far the two connectors are from
meeting as the link wants them) is reported instead; the planner drives it to zero.

Links are (male module, male connector, female module), the connector a number
(conro.core.ports) or a letter; module names are any hashable keys.
"""

import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import cast

import numpy as np

from ..core.ports import B, index
from ..model.graph import loops, spanning_tree
from .frames import (
    ConnectorPose,
    Dimensions,
    Transform,
    Vec,
    connector_frame,
    invert,
    joint_transform,
    mate_transform,
)

Link = tuple[str, int, str]  # (male module, male connector, female module)
AnyLink = tuple[str, int | str, str]  # the same, the connector a number or a letter
Angles = Mapping[str, Sequence[float]]  # {module: (pitch, yaw)} in radians


def norm_link(link: AnyLink) -> Link:
    a, c, b = link[0], link[1], link[2]
    return (a, c if isinstance(c, int) else index(c), b)


def rotation_error(r: Vec) -> Vec:
    """Rotation vector (axis times angle, radians) of the rotation matrix r."""
    cos = max(-1.0, min(1.0, (np.trace(r) - 1.0) / 2.0))
    angle = math.acos(cos)
    v = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    s = np.linalg.norm(v)
    if s < 1e-12:
        if angle < 1e-6:
            return np.zeros(3)
        # a half turn: the axis is the column of r + I with the largest norm
        m = r + np.eye(3)
        axis = m[:, int(np.argmax(np.linalg.norm(m, axis=0)))]
        return axis / np.linalg.norm(axis) * angle
    return v / s * angle


class Poses:
    """Where every module of the laid-out pieces is: `back[m]` and `front[m]` (4x4 world
    transforms of the two halves) and `closures`, one (link, metres, radians) per link
    that the spanning trees left out."""

    def __init__(self, mm: Dimensions) -> None:
        self.mm = mm
        self.back: dict[str, Transform] = {}
        self.front: dict[str, Transform] = {}
        self.loops: list[Link] = []  # links left out of the spanning trees

    def connector(self, m: str, c: int) -> ConnectorPose:
        """(point, outward normal, up) of connector c of module m, in the world."""
        t = self.back[m] if c == B else self.front[m]
        point, normal = connector_frame(self.mm, c)
        rot = t[:3, :3]
        return t[:3, 3] + rot @ point, rot @ normal, rot[:, 2].copy()

    def closure(self, link: Link) -> tuple[float, float, Vec]:
        """(position error m, angle error rad, 6-vector) of a loop link: the partner's back
        frame as the link would put it, against where its own tree put it."""
        a, c, b = link
        want = self.front[a] @ mate_transform(self.mm, c)
        have = self.back[b]
        dp = have[:3, 3] - want[:3, 3]
        dr = rotation_error(want[:3, :3].T @ have[:3, :3])
        return float(np.linalg.norm(dp)), float(np.linalg.norm(dr)), np.concatenate([dp, dr])

    @property
    def closures(self) -> list[tuple[Link, float, float]]:
        return [(link, *self.closure(link)[:2]) for link in self.loops]


def forward(
    mm: Dimensions,
    links: Iterable[AnyLink],
    angles: Angles,
    roots: Mapping[str, Transform],
    poses: Poses | None = None,
) -> Poses:
    """Lay out the pieces of `links` that hold the modules of `roots` ({module: 4x4 back
    frame}), with `angles` {module: (pitch, yaw)} in radians (missing: straight).  A
    module in no link is laid out alone if it is a root.  Returns a Poses."""
    out = poses if poses is not None else Poses(mm)
    adj: dict[str, list[Link]] = {}
    for link in links:
        a, c, b = norm_link(link)
        adj.setdefault(a, []).append((a, c, b))
        adj.setdefault(b, []).append((a, c, b))
    joint: dict[str, Transform] = {}
    mates = {c: mate_transform(mm, c) for c in (1, 2, 3)}
    unmates = {c: invert(t) for c, t in mates.items()}

    def edges(here: str) -> Iterator[tuple[Link, str]]:
        return ((link, link[2] if link[0] == here else link[0]) for link in adj.get(here, ()))

    def jt(m: str) -> Transform:
        if m not in joint:
            p, y = angles.get(m, (0.0, 0.0))
            joint[m] = joint_transform(mm, p, y)
        return joint[m]

    for root, pose in roots.items():
        if root in out.back:
            continue
        # modules placed before (other roots, or poses=) stay put: links to them close loops
        order, via = spanning_tree(root, edges, known=out.back)
        out.back[root] = pose
        out.front[root] = pose @ jt(root)
        for m in order[1:]:
            a, c, b = cast(tuple[str, Link], via[m])[1]  # only the root has no parent
            if m == b:  # m hangs on a's male connector c
                out.back[b] = out.front[a] @ mates[c]
                out.front[b] = out.back[b] @ jt(b)
            else:  # m holds the parent b on its connector c
                out.front[a] = out.back[b] @ unmates[c]
                out.back[a] = out.front[a] @ invert(jt(a))
        out.loops += loops(order, edges, via)
    return out


__all__ = ["Angles", "AnyLink", "Link", "Poses", "forward", "norm_link", "rotation_error"]

"""Kinematic collision checks: the modules' halves as boxes, as the MuJoCo model has them.

Each half is a box `clearance` inside its connector faces (so two docked neighbours, whose
connectors meet, do not touch) and the module's full height.  Two halves of one module
never collide (the joint between them is not modelled, as in MuJoCo).  Overlap is found
with the separating-axis test for oriented boxes, all pairs at once.
"""

import itertools
from collections.abc import Iterable

import numpy as np
import numpy.typing as npt

from .fk import Poses
from .frames import Dimensions, Vec

Boxes = tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.intp]]

_EPS = 1e-9


def half_extents(mm: Dimensions) -> Vec:
    return np.array([mm.half_length / 2 - mm.clearance, mm.width / 2 - mm.clearance, mm.height / 2])


def boxes(mm: Dimensions, poses: Poses, modules: Iterable[str]) -> Boxes:
    """(centres n x 3, rotations n x 3 x 3, owner index n) of the halves of `modules`."""
    ahead = np.array([mm.joint_gap / 2 + mm.half_length / 2, 0.0, 0.0])
    centres: list[Vec] = []
    rots: list[npt.NDArray[np.float64]] = []
    owner: list[int] = []
    for k, m in enumerate(modules):
        back, front = poses.back[m], poses.front[m]
        centres += [back[:3, 3], front[:3, 3] + front[:3, :3] @ ahead]
        rots += [back[:3, :3], front[:3, :3]]
        owner += [k, k]
    return np.array(centres), np.array(rots), np.array(owner)


def _overlap(
    ca: npt.NDArray[np.float64],
    ra: npt.NDArray[np.float64],
    cb: npt.NDArray[np.float64],
    rb: npt.NDArray[np.float64],
    e: Vec,
) -> npt.NDArray[np.bool_]:
    """Boolean array: do box pairs (arrays over pairs) overlap?  Same extents e."""
    t = np.einsum("pji,pj->pi", ra, cb - ca)  # centre offset in a's frame
    rm = np.einsum("pki,pkj->pij", ra, rb)  # b's axes in a's frame
    ab = np.abs(rm) + _EPS
    sep = np.zeros(len(t), dtype=bool)
    for i in range(3):
        sep |= np.abs(t[:, i]) > e[i] + ab[:, i, :] @ e
        sep |= np.abs(np.einsum("pk,pk->p", t, rm[:, :, i])) > ab[:, :, i] @ e + e[i]
    for i, j in itertools.product(range(3), range(3)):
        i1, i2, j1, j2 = (i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3
        lhs = np.abs(t[:, i2] * rm[:, i1, j] - t[:, i1] * rm[:, i2, j])
        rhs = (
            e[i1] * ab[:, i2, j]
            + e[i2] * ab[:, i1, j]
            + e[j1] * ab[:, i, j2]
            + e[j2] * ab[:, i, j1]
        )
        sep |= lhs > rhs
    return ~sep


def collisions(
    mm: Dimensions, poses: Poses, modules: Iterable[str], margin: float = 0.0
) -> list[tuple[str, str]]:
    """Sorted pairs (module, module) of `modules` whose halves overlap, each box grown by
    `margin` metres on every side (negative: let them sink in that far)."""
    modules = list(modules)
    if len(modules) < 2:
        return []
    c, r, owner = boxes(mm, poses, modules)
    i, j = np.triu_indices(len(c), 1)
    keep = owner[i] != owner[j]
    i, j = i[keep], j[keep]
    e = half_extents(mm) + margin
    hit = _overlap(c[i], r[i], c[j], r[j], e)
    pairs = {
        tuple(sorted((modules[owner[a]], modules[owner[b]]), key=str))
        for a, b in zip(i[hit], j[hit], strict=True)
    }
    return sorted(pairs, key=lambda p: (str(p[0]), str(p[1])))


def collide_between(
    mm: Dimensions, poses: Poses, these: Iterable[str], those: Iterable[str], margin: float = 0.0
) -> bool:
    """Does any half of `these` overlap any half of `those` (two disjoint sets)?"""
    these, those = list(these), list(those)
    if not these or not those:
        return False
    ca, ra, _ = boxes(mm, poses, these)
    cb, rb, _ = boxes(mm, poses, those)
    grid_i, grid_j = np.meshgrid(np.arange(len(ca)), np.arange(len(cb)), indexing="ij")
    i, j = grid_i.ravel(), grid_j.ravel()
    return bool(_overlap(ca[i], ra[i], cb[j], rb[j], half_extents(mm) + margin).any())


def lowest_point(mm: Dimensions, poses: Poses, modules: Iterable[str]) -> float:
    """Height (m) of the lowest box corner of `modules`: below 0 is into the floor."""
    c, r, _ = boxes(mm, poses, list(modules))
    e = half_extents(mm)
    reach = np.abs(r[:, 2, :]) @ e  # how far each box reaches down from its centre
    return float((c[:, 2] - reach).min())


__all__ = ["boxes", "collide_between", "collisions", "half_extents", "lowest_point"]

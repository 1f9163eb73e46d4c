"""A module's frames: where its connectors are, how its joints turn, how a link sits.

Frames: x points from the back connector towards the front, y to the left, z up.  The
back half's body frame is at the centre of the back half; the front half's frame is at
the joints.  The pitch joint turns about -y (positive pitch lifts the front), then the
yaw joint about the pitched z (positive yaw turns the front to the left): the MuJoCo
model of conro.physics has the same frames, axes and order.  A link `A.c-B.b` puts B's
back connector on A's connector c, facing it: B's x axis along c's outward normal, both
z axes up.

`mm` is anything with the dimensions of a module (conro.physics.model.ModuleModel):
half_length, width, height, joint_gap, clearance (metres) and joint_range (degrees).
Transforms are 4x4 numpy arrays; angles are radians unless a name says degrees.
"""

import math
from typing import Protocol

import numpy as np
import numpy.typing as npt

from ..core.joints import step_to_deg
from ..core.ports import B, F, L, R

MATE_YAW = {F: 0.0, L: math.pi / 2, R: -math.pi / 2}

Vec = npt.NDArray[np.float64]  # a point or a direction (3,)
Transform = npt.NDArray[np.float64]  # a 4x4 homogeneous transform
ConnectorPose = tuple[Vec, Vec, Vec]  # (point, outward normal, up) of a connector


class Dimensions(Protocol):
    """What the kinematics read of a module's model (read-only), in metres and degrees."""

    @property
    def half_length(self) -> float: ...
    @property
    def width(self) -> float: ...
    @property
    def height(self) -> float: ...
    @property
    def joint_gap(self) -> float: ...
    @property
    def clearance(self) -> float: ...
    @property
    def joint_range(self) -> float: ...
    @property
    def capture_distance(self) -> float: ...
    @property
    def capture_angle(self) -> float: ...


def front_offset(mm: Dimensions) -> Vec:
    """Front-half frame (at the joints) in the back-half frame, joints straight."""
    return np.array([mm.half_length / 2 + mm.joint_gap / 2, 0.0, 0.0])


def connector_frame(mm: Dimensions, c: int) -> tuple[Vec, Vec]:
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


def mate_pose(mm: Dimensions, c: int) -> tuple[Vec, float]:
    """(position, yaw) of the docked module's back-half frame in this module's front frame."""
    point, normal = connector_frame(mm, c)
    return point + normal * (mm.half_length / 2), MATE_YAW[c]


def rot_z(yaw: float) -> npt.NDArray[np.float64]:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(angle: float) -> npt.NDArray[np.float64]:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def transform(rot: npt.ArrayLike | None = None, pos: npt.ArrayLike | None = None) -> Transform:
    """4x4 homogeneous transform from a rotation (3x3) and a translation."""
    t = np.eye(4)
    if rot is not None:
        t[:3, :3] = rot
    if pos is not None:
        t[:3, 3] = pos
    return t


def joint_transform(mm: Dimensions, pitch: float, yaw: float) -> Transform:
    """Back-half frame -> front-half frame for joint angles (radians from straight)."""
    return transform(rot_y(-pitch) @ rot_z(yaw), front_offset(mm))


def mate_transform(mm: Dimensions, c: int) -> Transform:
    """Front frame of a module -> back frame of the module docked on its connector c."""
    pos, yaw = mate_pose(mm, c)
    return transform(rot_z(yaw), pos)


def invert(t: Transform) -> Transform:
    rot = t[:3, :3]
    return transform(rot.T, -rot.T @ t[:3, 3])


def steps_to_angles(mm: Dimensions, pitch_step: int, yaw_step: int) -> tuple[float, ...]:
    """Joint angles (radians) for servo steps 0..254 (127 straight), as the servos reach
    them: clipped to +-joint_range like the MuJoCo actuators' control range."""
    lim = mm.joint_range
    return tuple(math.radians(min(lim, max(-lim, step_to_deg(s)))) for s in (pitch_step, yaw_step))


def flat_pose(mm: Dimensions, x: float = 0.0, y: float = 0.0, heading: float = 0.0) -> Transform:
    """A module's back-half frame lying on the floor at (x, y), turned by `heading`."""
    return transform(rot_z(heading), (x, y, mm.height / 2))


__all__ = [
    "MATE_YAW",
    "ConnectorPose",
    "Dimensions",
    "Transform",
    "Vec",
    "connector_frame",
    "flat_pose",
    "front_offset",
    "invert",
    "joint_transform",
    "mate_pose",
    "mate_transform",
    "rot_y",
    "rot_z",
    "steps_to_angles",
    "transform",
]

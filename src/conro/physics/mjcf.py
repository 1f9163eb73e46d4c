"""The MuJoCo model of a robot: every module that the run can ever have, a floor, servos,
and one weld per male connector (switched on and retargeted at run time).

Modules collide with the floor and with each other (so that pieces cannot pass through
one another), but a module's halves do not collide with each other.  Each half's box is
`clearance` smaller than its nominal size on every side face, so that two welded
neighbours, whose connectors sit exactly together, do not touch.
"""

import math
from collections.abc import Iterable, Sequence

from ..core.ports import MALES
from .geometry import FlatPose, front_offset, yaw_quat
from .model import ModuleModel

PARK = 50.0  # modules that are not (or no longer) in the robot wait out here


def park_position(mm: ModuleModel, k: int) -> tuple[float, float, float]:
    """Where physics slot k's module waits while it is not in the robot."""
    return (PARK + 0.3 * k, PARK, mm.height / 2)


def body(k: int) -> str:
    return f"mod{k}"


def front(k: int) -> str:
    return f"mod{k}f"


def weld(k: int, c: int) -> str:
    return f"w{k}_{c}"


def _v(*xs: float) -> str:
    return " ".join(f"{x:.6g}" for x in xs)


def build_xml(mm: ModuleModel, poses: Sequence[FlatPose | None], count: int) -> str:
    """MJCF text for `count` modules; `poses[k]` is (position, yaw) or None (parked)."""
    hl, w, h = mm.half_length, mm.width, mm.height
    cl = mm.clearance
    box = _v(hl / 2 - cl, w / 2 - cl, h / 2)
    rng = math.radians(mm.joint_range)
    ts = mm.timestep
    stiff = _v(2 * ts, 1)
    out = [
        '<mujoco model="conro">',
        '<compiler angle="radian" autolimits="true"/>',
        f'<option timestep="{ts:.6g}" integrator="implicitfast" cone="elliptic"/>',
        '<visual><global offwidth="1280" offheight="720"/><quality shadowsize="0"/>'
        '<headlight ambient=".45 .45 .45" diffuse=".6 .6 .6"/></visual>',
        "<asset>",
        '<texture name="grid" type="2d" builtin="checker" width="256" height="256"'
        ' rgb1=".82 .84 .86" rgb2=".72 .74 .77"/>',
        '<material name="floor" texture="grid" texrepeat="10 10"/>',
        '<material name="back" rgba=".15 .35 .7 1"/>',
        '<material name="front" rgba=".95 .6 .15 1"/>',
        '<material name="joint" rgba=".2 .2 .2 1"/>',
        "</asset>",
        "<default>",
        f'<geom contype="1" conaffinity="3" friction="{mm.friction:.6g} 0.005 0.0001"'
        f' solref="{stiff}"/>',
        f'<joint armature="{mm.armature:.6g}" damping="{mm.joint_damping:.6g}"'
        f' range="{-rng:.6g} {rng:.6g}"/>',
        "</default>",
        "<worldbody>",
        '<geom name="floor" type="plane" size="0 0 1" material="floor" contype="2"'
        ' conaffinity="1"/>',
    ]
    jx = front_offset(mm)[0]
    for k in range(count):
        pose = poses[k]
        pos: Iterable[float]  # a parked module's point, or a laid-out position
        if pose is None:
            pos, yaw = park_position(mm, k), 0.0
        else:
            pos, yaw = pose
        out += [
            f'<body name="{body(k)}" pos="{_v(*pos)}" quat="{_v(*yaw_quat(yaw))}">',
            "<freejoint/>",
            f'<geom type="box" size="{box}" mass="{mm.half_mass:.6g}" material="back"/>',
            f'<body name="{body(k)}l" pos="{_v(jx, 0, 0)}">',
            f'<joint name="{body(k)}p" axis="0 -1 0"/>',
            f'<geom type="box" size="{_v(mm.joint_gap / 2, w / 4, h / 4)}"'
            f' mass="{mm.link_mass:.6g}" material="joint" contype="0" conaffinity="0"/>',
            f'<body name="{front(k)}">',
            f'<joint name="{body(k)}y" axis="0 0 1"/>',
            f'<geom type="box" pos="{_v(mm.joint_gap / 2 + hl / 2, 0, 0)}"'
            f' size="{box}" mass="{mm.half_mass:.6g}" material="front"/>',
            "</body></body></body>",
        ]
    out.append("</worldbody>")
    out.append("<contact>")
    for k in range(count):
        out.append(f'<exclude body1="{body(k)}" body2="{front(k)}"/>')
    out.append("</contact>")
    out.append("<actuator>")
    force = _v(-mm.servo_torque, mm.servo_torque)
    for k in range(count):
        for j in ("p", "y"):
            out.append(
                f'<position joint="{body(k)}{j}" kp="{mm.servo_kp:.6g}" kv="{mm.servo_kv:.6g}"'
                f' ctrlrange="{-rng:.6g} {rng:.6g}" forcerange="{force}"/>'
            )
    out.append("</actuator>")
    out.append("<equality>")
    for k in range(count):
        for c in MALES:
            out.append(
                f'<weld name="{weld(k, c)}" body1="{front(k)}" active="false"'
                f' solref="{stiff}" solimp="0.99 0.999 0.001 0.5 2"/>'
            )
    out.append("</equality>")
    out.append("</mujoco>")
    return "\n".join(out)


__all__ = ["PARK", "body", "build_xml", "front", "park_position", "weld"]

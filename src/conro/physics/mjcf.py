"""The MuJoCo model of a robot: every module that the run can ever have, a floor, servos,
and one weld per male connector (switched on and retargeted at run time).  Built with
MjSpec, MuJoCo's model-editing API that mirrors MJCF element for element.

Modules collide with the floor and with each other (so that pieces cannot pass through
one another), but a module's halves do not collide with each other.  Each half's box is
`clearance` smaller than its nominal size on every side face, so that two welded
neighbours, whose connectors sit exactly together, do not touch.
"""

import math
from collections.abc import Iterable, Sequence

import mujoco

from ..core.ports import MALES
from .geometry import FlatPose, front_offset, yaw_quat
from .model import ModuleModel

BOX, PLANE = mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_PLANE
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


def _g(*xs: float) -> list[float]:
    """Numbers to 6 significant digits, as the MJCF text this builder replaced wrote them:
    the compiled model stays bit for bit what it was (a rolling ring's path changes with
    the 7th digit of the joint range), and so does every physics result."""
    return [float(f"{x:.6g}") for x in xs]


def build_spec(mm: ModuleModel, poses: Sequence[FlatPose | None], count: int) -> mujoco.MjSpec:
    """The MuJoCo model of `count` modules, as an MjSpec (compile() gives the MjModel);
    `poses[k]` is (position, yaw) or None (parked)."""
    hl, w, h = mm.half_length, mm.width, mm.height
    cl = mm.clearance
    box = _g(hl / 2 - cl, w / 2 - cl, h / 2)
    rng = _g(-math.radians(mm.joint_range), math.radians(mm.joint_range))
    stiff = _g(2 * mm.timestep, 1)  # the stiffest solref the timestep allows
    (half_mass,) = _g(mm.half_mass)
    spec = mujoco.MjSpec()
    spec.modelname = "conro"
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    (spec.option.timestep,) = _g(mm.timestep)
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    _look(spec)
    geom, joint = spec.default.geom, spec.default.joint
    geom.contype, geom.conaffinity = 1, 3  # modules touch the floor (2) and each other (1)
    geom.friction = _g(mm.friction, 0.005, 0.0001)
    geom.solref = stiff
    (joint.armature,) = _g(mm.armature)
    joint.damping = _g(mm.joint_damping, 0, 0)  # linear damping only (the polynomial's first)
    joint.range = rng
    spec.worldbody.add_geom(
        name="floor", type=PLANE, size=[0, 0, 1], material="floor", contype=2, conaffinity=1
    )
    jx = _g(front_offset(mm)[0], 0, 0)
    for k in range(count):
        pose = poses[k]
        pos: Iterable[float]  # a parked module's point, or a laid-out position
        pos, yaw = pose if pose is not None else (park_position(mm, k), 0.0)
        back = spec.worldbody.add_body(name=body(k), pos=_g(*pos), quat=_g(*yaw_quat(yaw)))
        back.add_freejoint()
        back.add_geom(type=BOX, size=box, mass=half_mass, material="back")
        link = back.add_body(name=body(k) + "l", pos=jx)
        link.add_joint(name=body(k) + "p", axis=[0, -1, 0])
        link.add_geom(
            type=BOX, size=_g(mm.joint_gap / 2, w / 4, h / 4), mass=_g(mm.link_mass)[0],
            material="joint", contype=0, conaffinity=0,
        )  # fmt: skip
        half = link.add_body(name=front(k))
        half.add_joint(name=body(k) + "y", axis=[0, 0, 1])
        half.add_geom(
            type=BOX, pos=_g(mm.joint_gap / 2 + hl / 2, 0, 0), size=box, mass=half_mass,
            material="front",
        )  # fmt: skip
    for k in range(count):  # a module's own halves do not collide
        spec.add_exclude(bodyname1=body(k), bodyname2=front(k))
    kp, kv = _g(mm.servo_kp, mm.servo_kv)
    for k in range(count):
        for j in ("p", "y"):
            servo = spec.add_actuator(
                target=body(k) + j, trntype=mujoco.mjtTrn.mjTRN_JOINT, ctrlrange=rng,
                forcerange=_g(-mm.servo_torque, mm.servo_torque),
            )  # fmt: skip
            servo.set_to_position(kp=kp, kv=kv)
    for k in range(count):
        for c in MALES:  # to the world until a dock retargets it (world.py)
            eq = spec.add_equality(
                name=weld(k, c), type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY,
                name1=front(k), active=False, solref=stiff, solimp=[0.99, 0.999, 0.001, 0.5, 2],
            )  # fmt: skip
            eq.data[0:3] = 0  # the anchor at the body's origin, as in MJCF (MjSpec: 0 1 0)
    return spec


def _look(spec: mujoco.MjSpec) -> None:
    """How a picture of the model looks: the offscreen buffer, light, floor and colours."""
    spec.visual.global_.offwidth, spec.visual.global_.offheight = 1280, 720
    spec.visual.quality.shadowsize = 0
    spec.visual.headlight.ambient = [0.45, 0.45, 0.45]
    spec.visual.headlight.diffuse = [0.6, 0.6, 0.6]
    spec.add_texture(
        name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, width=256, height=256,
        rgb1=[0.82, 0.84, 0.86], rgb2=[0.72, 0.74, 0.77],
    )  # fmt: skip
    floor = spec.add_material(name="floor", texrepeat=[10, 10])
    floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
    spec.add_material(name="back", rgba=[0.15, 0.35, 0.7, 1])
    spec.add_material(name="front", rgba=[0.95, 0.6, 0.15, 1])
    spec.add_material(name="joint", rgba=[0.2, 0.2, 0.2, 1])


__all__ = ["PARK", "body", "build_spec", "front", "park_position", "weld"]

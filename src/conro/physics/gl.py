"""Which OpenGL backend mujoco renders with, chosen only when a picture is asked for.

MuJoCo's documented way to render headless is the MUJOCO_GL environment variable, read
once when mujoco is first imported (egl or osmesa; glfw needs a display).  So the choice
is made here, by the code that is about to render, before anything imports mujoco; a
user's own MUJOCO_GL always stands, and once mujoco is imported nothing is changed.
"""

import os
import sys


def headless() -> bool:
    """True on a Linux machine without a display (where GLFW cannot open a context)."""
    return sys.platform.startswith("linux") and not os.environ.get("DISPLAY")


def prefer_headless_gl() -> None:
    """Ask for EGL (Mesa has it) if rendering is about to start on a machine without a
    display, mujoco has not been imported yet and the user has not chosen a backend."""
    if "mujoco" not in sys.modules and "MUJOCO_GL" not in os.environ and headless():
        os.environ["MUJOCO_GL"] = "egl"


def hint() -> str:
    """What to tell someone whose offscreen rendering failed."""
    chosen = os.environ.get("MUJOCO_GL")
    if headless() and chosen in (None, "", "glfw"):
        return "there is no display: set MUJOCO_GL=egl (or osmesa) before mujoco is first imported"
    return "it needs EGL (libEGL, e.g. Mesa) or another backend through MUJOCO_GL=osmesa"

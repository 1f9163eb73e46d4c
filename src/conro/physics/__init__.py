"""The MuJoCo host: the same controllers drive CONRO modules in a physics engine.

`model.py` holds the module's parameter table, `geometry.py` the connector frames,
`mjcf.py` builds the MuJoCo model, `world.py` is the host (the simulator's World with
joints, welds and docking made physical), `motion.py` records centre-of-mass paths and
`video.py` renders offscreen.  Nothing here is imported by the controller core.
"""

import os
import sys

VIDEO_FORMATS = (".mp4", ".gif")  # what conro run --video writes

# Offscreen rendering needs a GL backend chosen before mujoco is first imported.  On a
# Linux machine without a display that is EGL (Mesa has it); elsewhere mujoco's own
# choice stands, and a user's MUJOCO_GL is always kept.
if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")

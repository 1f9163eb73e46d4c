"""The MuJoCo host: the same controllers drive CONRO modules in a physics engine.

`model.py` holds the module's parameter table, `geometry.py` the connector frames,
`mjcf.py` builds the MuJoCo model, `world.py` is the host (the simulator's World with
joints, welds and docking made physical), `motion.py` records centre-of-mass paths and
`video.py` renders offscreen.  Nothing here is imported by the controller core.
"""

import os

# Offscreen rendering needs a GL backend chosen before mujoco is first imported; EGL works
# with the machine's Mesa and needs no display.  A user's own choice is kept.
os.environ.setdefault("MUJOCO_GL", "egl")

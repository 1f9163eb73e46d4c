"""The MuJoCo host: the same controllers drive CONRO modules in a physics engine.

`model.py` holds the module's parameter table, `geometry.py` the connector frames,
`mjcf.py` builds the MuJoCo model (MjSpec), `world.py` is the host (the simulator's World with
joints, welds and docking made physical), `motion.py` records centre-of-mass paths and
`video.py` renders offscreen (`gl.py` picks its OpenGL backend when a video is asked
for).  Nothing here is imported by the controller core, and importing it changes nothing
in the process.
"""

VIDEO_FORMATS = (".mp4", ".gif")  # what conro run --video writes

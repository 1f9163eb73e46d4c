"""The MuJoCo host: the same controllers drive CONRO modules in a physics engine.

`model.py` holds the module's parameter table, `geometry.py` the connector frames,
`mjcf.py` builds the MuJoCo model (MjSpec), `body.py` is the modules' body (the host
interface of sim/body.py: joints, welds and docking made physical, and the clock),
`hand.py` places modules by hand, `world.py` is the host (the simulator's World with that
body), `motion.py` records centre-of-mass paths and
`video.py` renders offscreen (`gl.py` picks its OpenGL backend when a video is asked
for).  Nothing here is imported by the controller core, and importing it changes nothing
in the process.
"""

VIDEO_FORMATS = (".mp4", ".gif")  # what conro run --video writes

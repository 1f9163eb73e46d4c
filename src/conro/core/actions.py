"""What a controller asks its host to do.  Every action is a tuple (OP, a, b).

    (LINE, c, level)      set the outgoing handshake line of connector c to 0 or 1
    (SEND, c, frame)      put the bytes `frame` on the outgoing line of c (8N1 serial),
                          starting the link's preparation time T3 from now
    (PROBE, mask, sigs)   emit one narrow probing pulse on every connector c whose bit is
                          set, carrying the link signature sigs[c]
    (TIMER, key, delay)   call on_timer(key) after `delay` local seconds (registry.py)
    (JOINT, joint, step)  move joint PITCH or YAW to step 0..254
    (DOCK, c, None)       engage the docking latch of connector c
    (UNDOCK, c, None)     release connector c
    (NOTE, what, detail)  tell whoever watches (observer, log); no effect on the robot
    (SENSE, c, None)      read the docking (infrared) receiver of connector c; the host
                          answers with on_sense(c, reading) once the reading is taken

Constants are plain ints so that the host's dispatch is one comparison, on MicroPython too.
"""

LINE = 1
SEND = 2
PROBE = 3
TIMER = 4
JOINT = 5
DOCK = 6
UNDOCK = 7
NOTE = 8
SENSE = 9

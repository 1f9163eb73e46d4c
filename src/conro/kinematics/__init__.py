"""CONRO kinematics, no dynamics: the geometry every host and the planner share.

`frames` holds a module's frames (the MuJoCo model's, conro.physics builds on them), `fk`
lays pieces out from joint angles and links, `capture` is the one rule by which a DOCK
finds its partner, `collide` checks modules for overlap (boxes), and `infrared` models
what a docking connector's IR receiver senses of a partner's emitter (`receiver` holds
the receiver's parameters, without numpy, for the scenarios and hosts that only carry
them).  Numpy only; it imports nothing above conro.core and conro.model.
"""

# A caterpillar tuned in the physics backend (bench/physics.py): a slower, fuller wave,
# each module 0.4 of a cycle behind the one before it.  With the hardware-like physics
# parameters a 10-module snake makes about 84 cm/min with it, against about 29 cm/min
# with the default caterpillar.  Use it as a scenario's `rules:` file.
behaviours:
  caterpillar:
    period: 4.0
    pitch: [0, 46, 65, 46, 0, -46, -65, -46]
    yaw: [0]

rules:
  - {task: move, gait: caterpillar, behaviour: caterpillar, phase: {axial: -0.4}}

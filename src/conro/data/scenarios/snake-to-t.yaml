# A 7-module snake is given `reconfigure` at its middle module m4, with a plan the modules
# carry out themselves: the m5-m6-m7 half swings round to m4's right side, the m1-m2-m3
# half folds onto m4's left side and lets go of m4's back.  Probing finds the new shape,
# FEATURE negotiates `move` again, and the T-shape does the butterfly stroke.
# Paths are connector hops from m4 on the snake as it was when the task was given.
name: snake-to-t
seed: 6
robot: snake:7
until: 40.0
events:
  - at: 1.0
    task:
      module: m4
      name: reconfigure
      then: move
      plan:
        - {path: [], connector: f, do: undock}                                # m4 lets m5 go
        - {path: [], connector: r, do: dock, to: {path: [f], connector: b}}    # m4.r to m5.b
        - {path: [], connector: l, do: dock, to: {path: [b, b, b], connector: b}}  # to m1.b
        - {path: [b], connector: f, do: undock}                               # m3 lets m4 go
expect:
  - {at: 35.0, component: [m1, m2, m3, m4, m5, m6, m7], gait: butterfly, task: move}

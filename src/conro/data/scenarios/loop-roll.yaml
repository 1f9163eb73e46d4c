# An 8-module loop (as in the hormone-control work) given `move`: it rolls.
name: loop-roll
seed: 4
robot: loop:8
until: 30.0
events:
  - {at: 1.0, task: {module: m1, name: move}}
expect:
  - {at: 25.0, component: [m1, m2, m3, m4, m5, m6, m7, m8], gait: rolling}

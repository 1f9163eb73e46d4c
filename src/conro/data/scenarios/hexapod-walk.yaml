# The nine-module insect of the paper's figure 1, given `move`: six-legged walk.
name: hexapod-walk
seed: 2
robot: hexapod
until: 30.0
events:
  - {at: 1.0, task: {module: s2, name: move}}
expect:
  - {at: 25.0, component: [L1, L2, L3, R1, R2, R3, s1, s2, s3], gait: six-legged-walk}

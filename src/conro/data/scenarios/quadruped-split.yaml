# The paper's first experiment: a walking quadruped is cut at its spine, each half goes on
# as a T-shape doing the butterfly stroke, then the halves are joined again.
name: quadruped-split
seed: 7
robot: quadruped
until: 60.0
events:
  - {at: 1.0, task: {module: s1, name: move}}
  - {at: 20.0, detach: "s1.f-s2.b"}
  - {at: 40.0, attach: "s1.f-s2.b"}
expect:
  - {at: 15.0, component: [L1, L2, R1, R2, s1, s2], gait: four-legged-walk, task: move}
  - {at: 35.0, component: [s1, L1, R1], gait: butterfly}
  - {at: 35.0, component: [s2, L2, R2], gait: butterfly}
  - {at: 55.0, component: [L1, L2, R1, R2, s1, s2], gait: four-legged-walk}

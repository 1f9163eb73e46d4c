# A running 10-module snake is cut into three pieces of 4, 4 and 2 modules: each goes on
# as an independent caterpillar.
name: snake-cut
seed: 3
robot: snake:10
until: 45.0
events:
  - {at: 1.0, task: {module: m1, name: move}}
  - {at: 20.0, detach: "m4.f-m5.b"}
  - {at: 20.0, detach: "m8.f-m9.b"}
expect:
  - {at: 15.0, component: [m1, m2, m3, m4, m5, m6, m7, m8, m9, m10], gait: caterpillar}
  - {at: 40.0, component: [m1, m2, m3, m4], gait: caterpillar}
  - {at: 40.0, component: [m5, m6, m7, m8], gait: caterpillar}
  - {at: 40.0, component: [m9, m10], gait: caterpillar}

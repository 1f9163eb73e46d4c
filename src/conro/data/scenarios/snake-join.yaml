# Three running caterpillars (3, 4 and 3 modules): two are joined into one, then the third
# joins too: one caterpillar of 10.
name: snake-join
seed: 5
robot:
  modules: [a1, a2, a3, b1, b2, b3, b4, c1, c2, c3]
  links: ["a1.f-a2.b", "a2.f-a3.b", "b1.f-b2.b", "b2.f-b3.b", "b3.f-b4.b", "c1.f-c2.b", "c2.f-c3.b"]
until: 60.0
events:
  - {at: 1.0, task: {module: a1, name: move}}
  - {at: 1.0, task: {module: b2, name: move}}
  - {at: 1.0, task: {module: c3, name: move}}
  - {at: 20.0, attach: "a3.f-b1.b"}
  - {at: 40.0, attach: "b4.f-c1.b"}
expect:
  - {at: 15.0, component: [a1, a2, a3], gait: caterpillar}
  - {at: 15.0, component: [b1, b2, b3, b4], gait: caterpillar}
  - {at: 15.0, component: [c1, c2, c3], gait: caterpillar}
  - {at: 35.0, component: [a1, a2, a3, b1, b2, b3, b4], gait: caterpillar}
  - {at: 35.0, component: [c1, c2, c3], gait: caterpillar}
  - {at: 55.0, component: [a1, a2, a3, b1, b2, b3, b4, c1, c2, c3], gait: caterpillar}

# Snakes of 1 to 10 modules, all given `move`: every length runs the caterpillar gait
# (the paper: with no change of program; with physics, snakes of more than 3 modules advance).
name: snake-lengths
seed: 1
robot:
  modules: [a1, b1, b2, c1, c2, c3, d1, d2, d3, d4, e1, e2, e3, e4, e5, f1, f2, f3, f4, f5, f6, g1, g2, g3, g4, g5, g6, g7, h1, h2, h3, h4, h5, h6, h7, h8, i1, i2, i3, i4, i5, i6, i7, i8, i9, j1, j2, j3, j4, j5, j6, j7, j8, j9, j10]
  links: ["b1.f-b2.b", "c1.f-c2.b", "c2.f-c3.b", "d1.f-d2.b", "d2.f-d3.b", "d3.f-d4.b", "e1.f-e2.b", "e2.f-e3.b", "e3.f-e4.b", "e4.f-e5.b", "f1.f-f2.b", "f2.f-f3.b", "f3.f-f4.b", "f4.f-f5.b", "f5.f-f6.b", "g1.f-g2.b", "g2.f-g3.b", "g3.f-g4.b", "g4.f-g5.b", "g5.f-g6.b", "g6.f-g7.b", "h1.f-h2.b", "h2.f-h3.b", "h3.f-h4.b", "h4.f-h5.b", "h5.f-h6.b", "h6.f-h7.b", "h7.f-h8.b", "i1.f-i2.b", "i2.f-i3.b", "i3.f-i4.b", "i4.f-i5.b", "i5.f-i6.b", "i6.f-i7.b", "i7.f-i8.b", "i8.f-i9.b", "j1.f-j2.b", "j2.f-j3.b", "j3.f-j4.b", "j4.f-j5.b", "j5.f-j6.b", "j6.f-j7.b", "j7.f-j8.b", "j8.f-j9.b", "j9.f-j10.b"]
until: 30.0
events:
  - {at: 1.0, task: {module: a1, name: move}}
  - {at: 1.0, task: {module: b1, name: move}}
  - {at: 1.0, task: {module: c1, name: move}}
  - {at: 1.0, task: {module: d1, name: move}}
  - {at: 1.0, task: {module: e1, name: move}}
  - {at: 1.0, task: {module: f1, name: move}}
  - {at: 1.0, task: {module: g1, name: move}}
  - {at: 1.0, task: {module: h1, name: move}}
  - {at: 1.0, task: {module: i1, name: move}}
  - {at: 1.0, task: {module: j1, name: move}}
expect:
  - {at: 25.0, component: [a1], gait: caterpillar}
  - {at: 25.0, component: [b1, b2], gait: caterpillar}
  - {at: 25.0, component: [c1, c2, c3], gait: caterpillar}
  - {at: 25.0, component: [d1, d2, d3, d4], gait: caterpillar}
  - {at: 25.0, component: [e1, e2, e3, e4, e5], gait: caterpillar}
  - {at: 25.0, component: [f1, f2, f3, f4, f5, f6], gait: caterpillar}
  - {at: 25.0, component: [g1, g2, g3, g4, g5, g6, g7], gait: caterpillar}
  - {at: 25.0, component: [h1, h2, h3, h4, h5, h6, h7, h8], gait: caterpillar}
  - {at: 25.0, component: [i1, i2, i3, i4, i5, i6, i7, i8, i9], gait: caterpillar}
  - {at: 25.0, component: [j1, j2, j3, j4, j5, j6, j7, j8, j9, j10], gait: caterpillar}

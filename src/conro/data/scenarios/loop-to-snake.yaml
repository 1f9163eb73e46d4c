# A loop opens again: an 8-module snake closes itself into a loop and rolls (as in
# snake-to-loop.yaml); later m1 is given `reconfigure` back to a snake, lets go of the
# tail, and the snake straightens and crawls.  Both plans are computed when the file
# loads, each from the robot as it is at its time.
name: loop-to-snake
seed: 9
robot: snake:8
until: 70.0
events:
  - at: 1.0
    task: {module: m1, name: reconfigure, to: loop:8, then: move}
  - at: 35.0
    task: {module: m1, name: reconfigure, to: snake:8, then: move, priority: 1}
expect:
  - {at: 30.0, component: [m1, m2, m3, m4, m5, m6, m7, m8], gait: rolling, task: move}
  - {at: 65.0, component: [m1, m2, m3, m4, m5, m6, m7, m8], gait: caterpillar, task: move}

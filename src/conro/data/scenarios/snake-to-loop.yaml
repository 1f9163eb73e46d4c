# An 8-module snake closes itself into a loop and rolls, as the USC/ISI CONRO snake did
# (it found its own tail, formed a ring that stood on its side and rolled).  The goal is
# named (`to:`): the plan is computed when the file loads (`conro plan snake:8 --to
# loop:8` prints it): every module bends its yaw joint together until the head's back
# connector faces the tail's front one, then m1 docks under the guidance of its docking
# receiver.  Probing finds the new link, FEATURE negotiates `move`, and the loop rolls.
name: snake-to-loop
seed: 8
robot: snake:8
until: 40.0
events:
  - at: 1.0
    task: {module: m1, name: reconfigure, to: loop:8, then: move}
expect:
  - {at: 35.0, component: [m1, m2, m3, m4, m5, m6, m7, m8], gait: rolling, task: move}

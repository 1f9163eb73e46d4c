# The paper's snake to T-shape: a 7-module snake is given `reconfigure` at its middle
# module m4, and the modules rebuild themselves with their own joints.  The goal is a
# T-shape: m7 at its head with m1 and m2 as its legs (on m7.l and m7.r) and m3-m6 as its
# tail.  The plan is computed when the file loads (`conro plan snake:7 --at m4 --to ...`
# prints it, six steps): the snake curls until m1's back meets m7's left side and m7
# docks it under IR guidance; m2 lets go of m1, which stays on m7 as a leg; the rest
# curls the other way until m2's back meets m7's right side and m2 docks; m3 lets go of
# m2.  Probing finds each change, FEATURE negotiates `move`, and the T does the butterfly
# stroke.  (A T with arms of three on m4's sides cannot be reached by joints alone: its
# pieces would have to crawl to each other.)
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
      to:
        modules: [m1, m2, m3, m4, m5, m6, m7]
        links: [m3.f-m4.b, m4.f-m5.b, m5.f-m6.b, m6.f-m7.b, m7.l-m1.b, m7.r-m2.b]
expect:
  - {at: 35.0, component: [m1, m2, m3, m4, m5, m6, m7], gait: butterfly, task: move}

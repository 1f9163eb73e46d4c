"""The infrared receiver's parameters (kinematics/infrared.py is the model that uses them).

On their own, without numpy, so that a scenario and the simulator's body can hold them
without importing the geometry: a run that never docks or senses does not pay for it.
"""

from dataclasses import dataclass


@dataclass(frozen=True)
class Infrared:
    range: float = 0.25  # metres at which the signal is gone
    depth: float = 0.02  # metres the emitter and the receiver sit behind their faces
    sharpness: float = 2.0  # cone exponent k, at receiver and emitter
    noise: float = 0.05  # relative (gaussian) noise on the strength
    floor: int = 4  # readings below this are nothing
    bearing_step: float = 10.0  # degrees per bearing step
    bearing_steps: int = 3  # at most this many steps either way
    bearing_noise: float = 2.0  # degrees (gaussian)
    loss: float = 0.05  # probability that a reading is lost

"""Connector numbering shared by every layer.

A module has four docking connectors.  The controller knows them only as the small
integers below; names and the female/male rule live here so that the model layer and the
hosts agree with the core on one numbering.
"""

B = 0  # back, female
L = 1  # left, male
R = 2  # right, male
F = 3  # front, male

CONNECTORS = (B, L, R, F)
NAMES = "blrf"  # NAMES[c] is the letter of connector c
FEMALE = B
MALES = (L, R, F)
# How many connectors a 4-bit connector mask holds (bit c is connector c).
MASK_COUNT = (0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4)


def name(c):
    return NAMES[c]


def index(letter):
    """Connector number of a letter 'b', 'l', 'r' or 'f'; ValueError otherwise."""
    i = NAMES.find(letter) if len(letter) == 1 else -1
    if i < 0:
        raise ValueError("unknown connector %r (expected one of b, l, r, f)" % (letter,))
    return i


def is_male(c):
    return c != B

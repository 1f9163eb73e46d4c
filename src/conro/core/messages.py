"""Byte layouts of the negotiation messages (payloads inside a wire.py frame).

Big-endian, packed with struct (MicroPython has it too); a priority travels plus 32768 as
an unsigned 16-bit number.  The tree key (priority, generation, epoch, ticket) travels
whole in every message, so that a message of a tree a module has since left is never taken
for one of its current tree.  `info` is the sender's connector on the link (bits 0-1) and
whether the sender is a spine module (bit 2).

    key      prio H | gen I | epoch I | ticket I                                   14 bytes
    EXPLORE  task B | key | info B                                                 16 bytes
    ECHO     key | info B | count I | ends I | height H | lateral H | spines B
             | pieces B | flags B | role B | side B | seg H                        34 bytes
    START    task B | key | info B | total I | depth I | gait B | role B | side B
             | seg H | index h | axial i | lead f | age f                          43 bytes
    SYNC     key | age f                                                           18 bytes

Counts that only need to be compared with small numbers saturate instead of overflowing:
height (it only sets the start lead, itself capped) and lateral at 65535, spines and pieces
at 255 (the verdict asks for 1, 2, 3 or more spine modules and exactly one piece).  Ages are
32-bit floats: a tenth of a millisecond after a quarter of an hour.

ECHO: counts over the sender's subtree (modules, active connector ends, height, lateral
links, spine modules, spine pieces); flags bit 0: a module with exactly one lateral link,
bit 1: the subtree holds a spine module, and then (role, side, seg) is the sender's role
seen from it.  START: the component's module count, the receiver's depth, the gait, the
receiver's role and axial offset, the lead before the behaviours start, and the age of the
root's time reference when the frame arrives (filled in as the frame leaves, see
link.py).  SYNC: the age of the time reference, for the periodic re-synchronisation.
The kinds themselves are numbered in registry.py.
"""

import struct

F_HALF = 1
F_SPINE = 2

_OFF = 32768
_EXPLORE = ">BHIIIB"
_ECHO = ">HIIIBIIHHBBBBBH"
_START = ">BHIIIBIIBBBHhiff"
_SYNC = ">HIIIf"
_AGE = ">f"
_AGE_SIZE = 4
EXPLORE_SIZE = struct.calcsize(_EXPLORE)
ECHO_SIZE = struct.calcsize(_ECHO)
START_SIZE = struct.calcsize(_START)
SYNC_SIZE = struct.calcsize(_SYNC)

# The values a decode made last: a tree's key, a role, a module count.  The modules of one
# tree hold one key, most of them one role, all of them one count; handing out the object
# decoded before when the new one equals it makes them one object in a host that runs many
# modules (a simulator: 200 bytes a module) and changes nothing else (they are immutable).
_LAST = [None, None, None]
_KEY = 0
_ROLE = 1
_TOTAL = 2


def _shared(slot, value):
    """`value`, or the equal value decoded last into `slot`."""
    last = _LAST[slot]
    if value == last:
        return last
    _LAST[slot] = value
    return value


def encode_explore(task, key, info):
    return struct.pack(_EXPLORE, task, key[0] + _OFF, key[1], key[2], key[3], info)


def decode_explore(b):
    """(task code, key, info) or None."""
    if len(b) != EXPLORE_SIZE:
        return None
    task, prio, gen, epoch, ticket, info = struct.unpack(_EXPLORE, b)
    return task, _shared(_KEY, (prio - _OFF, gen, epoch, ticket)), info


def encode_echo(key, info, counts, flags, role):
    count, ends, height, lateral, spines, pieces = counts
    height = height if height < 65535 else 65535
    lateral = lateral if lateral < 65535 else 65535
    spines = spines if spines < 255 else 255
    pieces = pieces if pieces < 255 else 255
    seg = 0 if role[2] < 0 else role[2] if role[2] < 65535 else 65535
    return struct.pack(
        _ECHO,
        key[0] + _OFF,
        key[1],
        key[2],
        key[3],
        info,
        count,
        ends,
        height,
        lateral,
        spines,
        pieces,
        flags,
        role[0],
        role[1],
        seg,
    )


def decode_echo(b):
    """(key, info, counts, flags, role) or None; role is (role, side, seg, 0)."""
    if len(b) != ECHO_SIZE:
        return None
    v = struct.unpack(_ECHO, b)
    key = _shared(_KEY, (v[0] - _OFF, v[1], v[2], v[3]))
    return key, v[4], v[5:11], v[11], _shared(_ROLE, (v[12], v[13], v[14], 0))


def encode_start(task, key, info, total, depth, gait, role, axial, lead):
    seg = 0 if role[2] < 0 else role[2] if role[2] < 65535 else 65535
    index = role[3] if -32768 <= role[3] <= 32767 else (32767 if role[3] > 0 else -32768)
    return struct.pack(
        _START,
        task,
        key[0] + _OFF,
        key[1],
        key[2],
        key[3],
        info,
        total,
        depth,
        gait,
        role[0],
        role[1],
        seg,
        index,
        axial,
        lead,
        0.0,
    )


def decode_start(b):
    """(task, key, info, total, depth, gait, role, axial, lead, age) or None."""
    if len(b) != START_SIZE:
        return None
    v = struct.unpack(_START, b)
    return (
        v[0],
        _shared(_KEY, (v[1] - _OFF, v[2], v[3], v[4])),
        v[5],
        _shared(_TOTAL, v[6]),
        v[7],
        v[8],
        _shared(_ROLE, (v[9], v[10], v[11], v[12])),
        v[13],
        v[14],
        v[15],
    )


def encode_sync(key):
    return struct.pack(_SYNC, key[0] + _OFF, key[1], key[2], key[3], 0.0)


def decode_sync(b):
    """(key, age) or None."""
    if len(b) != SYNC_SIZE:
        return None
    prio, gen, epoch, ticket, age = struct.unpack(_SYNC, b)
    return _shared(_KEY, (prio - _OFF, gen, epoch, ticket)), age


def stamp(payload, age):
    """The payload of a START or SYNC with its age field set."""
    return payload[:-_AGE_SIZE] + struct.pack(_AGE, age)

"""Byte layouts of the negotiation messages (payloads inside a wire.py frame).

Big-endian, packed with struct (MicroPython has it too); a priority travels plus 32768 as
an unsigned 16-bit number.  The tree key (priority, epoch, ticket) travels whole in every
message, so that a message of a tree a module has since left is never taken for one of
its current tree.

    EXPLORE  task B | prio H | epoch I | ticket I                                  11 bytes
    ECHO     prio H | epoch I | ticket I | count I | ends I | height I             22 bytes
    START    task B | prio H | epoch I | ticket I | total I | edges I | height I
             | depth I                                                             27 bytes

count: modules in the sender's subtree; ends: active connector ends in it (twice its links
when every module sees the same links); height: its height.  total, edges and height
describe the whole tree; depth is the receiver's distance from the root.
"""

import struct

K_EXPLORE = 3
K_ECHO = 4
K_START = 5

_OFF = 32768
_EXPLORE = ">BHII"
_ECHO = ">HIIIII"
_START = ">BHIIIIII"
EXPLORE_SIZE = struct.calcsize(_EXPLORE)
ECHO_SIZE = struct.calcsize(_ECHO)
START_SIZE = struct.calcsize(_START)


def encode_explore(task, key):
    return struct.pack(_EXPLORE, task, key[0] + _OFF, key[1], key[2])


def decode_explore(b):
    """(task code, key) or None."""
    if len(b) != EXPLORE_SIZE:
        return None
    task, prio, epoch, ticket = struct.unpack(_EXPLORE, b)
    return task, (prio - _OFF, epoch, ticket)


def encode_echo(key, count, ends, height):
    return struct.pack(_ECHO, key[0] + _OFF, key[1], key[2], count, ends, height)


def decode_echo(b):
    """(key, count, ends, height) or None."""
    if len(b) != ECHO_SIZE:
        return None
    prio, epoch, ticket, count, ends, height = struct.unpack(_ECHO, b)
    return (prio - _OFF, epoch, ticket), count, ends, height


def encode_start(task, key, total, edges, height, depth):
    return struct.pack(_START, task, key[0] + _OFF, key[1], key[2], total, edges, height, depth)


def decode_start(b):
    """(task, key, total, edges, height, depth) or None."""
    if len(b) != START_SIZE:
        return None
    task, prio, epoch, ticket, total, edges, height, depth = struct.unpack(_START, b)
    return task, (prio - _OFF, epoch, ticket), total, edges, height, depth

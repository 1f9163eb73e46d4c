"""Byte layouts of the negotiation messages (payloads inside a wire.py frame).

All integers are unsigned big-endian; a priority is stored plus 32768.  The tree key
(priority, epoch, ticket) travels whole in every message, so that a message of a tree a
module has since left can never be taken for one of its current tree.

    EXPLORE  task u8 | prio u16 | epoch u32 | ticket u32                       11 bytes
    ECHO     prio u16 | epoch u32 | ticket u32 | count u24 | ends u24 | height u24   19
    START    task u8 | prio u16 | epoch u32 | ticket u32 | total u24 | edges u24
             | height u24 | depth u24                                          23 bytes

count: modules in the sender's subtree; ends: connector ends active in it (twice its
links, when every module sees the same links); height: its height.  total, edges and height
describe the whole tree; depth is the receiver's distance from the root.
"""

K_EXPLORE = 3
K_ECHO = 4
K_START = 5

_OFF = 32768


def _u(x, n):
    return int(x).to_bytes(n, "big")


def _get(b, i, n):
    return int.from_bytes(b[i : i + n], "big")


def _key_bytes(key):
    return _u(key[0] + _OFF, 2) + _u(key[1], 4) + _u(key[2], 4)


def _key_at(b, i):
    return (_get(b, i, 2) - _OFF, _get(b, i + 2, 4), _get(b, i + 6, 4))


def encode_explore(task, key):
    return _u(task, 1) + _key_bytes(key)


def decode_explore(b):
    """(task code, key) or None."""
    if len(b) != 11:
        return None
    return b[0], _key_at(b, 1)


def encode_echo(key, count, ends, height):
    return _key_bytes(key) + _u(count, 3) + _u(ends, 3) + _u(height, 3)


def decode_echo(b):
    """(key, count, ends, height) or None."""
    if len(b) != 19:
        return None
    return _key_at(b, 0), _get(b, 10, 3), _get(b, 13, 3), _get(b, 16, 3)


def encode_start(task, key, total, edges, height, depth):
    return (
        _u(task, 1) + _key_bytes(key) + _u(total, 3) + _u(edges, 3) + _u(height, 3) + _u(depth, 3)
    )


def decode_start(b):
    """(task, key, total, edges, height, depth) or None."""
    if len(b) != 23:
        return None
    return b[0], _key_at(b, 1), _get(b, 11, 3), _get(b, 14, 3), _get(b, 17, 3), _get(b, 20, 3)

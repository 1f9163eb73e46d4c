"""Frames on the wire: the bytes one module sends to its neighbour.

    byte 0        header: message kind (6 bits) << 2 | fresh bit << 1 | sequence bit
    bytes 1, 2    the sender's link signature: its pulse code << 2 | its connector
    bytes 3..n    payload, laid out by the message kind (docs/protocol.md)
    last byte     CRC-8 (polynomial 0x07) over header, signature and payload

The sequence bit is the alternating bit of the link layer: a frame that is sent again
after its acknowledgement went missing is recognised and not delivered twice.  The fresh
bit marks the first frame after the sender (re)found the link, so that a receiver that
never noticed the break does not take it for a copy.  The signature tells the receiver
which module's connector sent the frame: after a hot swap (a connector that meets another
partner with no gap) a frame from the new partner is never taken for a copy of the old
one's, and the change is noticed at the first frame.  A frame that does not decode is
dropped and counted by the caller, never raised.
"""

from .registry import kind_name  # noqa: F401  (the names of the kinds, for the hosts)

MAX_FRAME = 48  # bytes; the receiver's data timeout allows for a frame this long
OVERHEAD = 4  # header, signature and CRC: a frame is its payload plus these bytes


def crc8_table():
    """The 256 entries of CRC-8 with polynomial 0x07, one per byte value."""
    table = []
    for byte in range(256):
        crc = byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x07) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
        table.append(crc)
    return bytes(table)


_CRC = crc8_table()


def crc8(data, end):
    """CRC-8 (polynomial 0x07, initial value 0) of data[:end] (bytes or bytearray)."""
    return _crc8(data if type(data) is bytes else bytes(data), end, 0)


def _crc8(data, end, crc):
    # CRC-8 of data[:end] from the running value crc.  (bytes only: the compiled build
    # reads them in place, wire.pxd, where a byte view of any buffer would be made and
    # checked at every frame, dearer than the CRC itself.)
    table = _CRC
    for i in range(end):
        crc = table[crc ^ data[i]]
    return crc


_BYTE = tuple(bytes((k,)) for k in range(256))  # each byte value as a one-byte bytes


def encode_frame(kind, seq, payload=b"", fresh=0, sig=0):
    """The bytes of a frame: header, signature, payload, CRC (ValueError if too long)."""
    n = len(payload) + OVERHEAD
    if n > MAX_FRAME:
        raise ValueError("frame of %d bytes exceeds MAX_FRAME" % n)
    h = ((kind & 0x3F) << 2) | ((fresh & 1) << 1) | (seq & 1)
    hi = (sig >> 8) & 0xFF
    lo = sig & 0xFF
    if type(payload) is not bytes:
        payload = bytes(payload)
    # The CRC runs over header, signature and payload; the frame is joined from ready
    # one-byte objects and the payload (a frame is made at every message: few objects).
    table = _CRC
    crc = _crc8(payload, n - OVERHEAD, table[table[table[h] ^ hi] ^ lo])
    return b"".join((_BYTE[h], _BYTE[hi], _BYTE[lo], payload, _BYTE[crc]))


def decode_frame(data):
    """(kind, seq, fresh, signature, payload) of a well-formed frame, or None."""
    # (bytes whatever the frame was: the payload handed up is bytes, and the compiled
    # build reads them in place)
    frame = data if type(data) is bytes else bytes(data)
    n = len(frame)
    if n < OVERHEAD or n > MAX_FRAME or _crc8(frame, n - 1, 0) != frame[n - 1]:
        return None
    h = frame[0]
    return h >> 2, h & 1, (h >> 1) & 1, frame[1] << 8 | frame[2], frame[3 : n - 1]

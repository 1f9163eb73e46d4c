"""`json.dumps(obj, indent=2)`'s text in pieces, written quickly for a big robot's result.

With an indent, the json module encodes in Python, one piece per value (600,000 pieces
for the module and link lists of a 100,000-module result).  Here the dicts and lists are
walked the same way, but a list of strings (those long lists) is joined from the C
encoder's strings a slice at a time, and any other value is json.dumps'd whole and
indented where it sits (JSON text has no raw line breaks inside its strings, so indenting
a value's lines is exact).  The text is the same, byte for byte (tests/test_json_text.py).
"""

import json
from collections.abc import Iterator
from itertools import islice
from json.encoder import encode_basestring_ascii  # what json.dumps uses (ensure_ascii)
from typing import Any

_INDENT = "  "
_SLICE = 2048  # items of a long list or dict joined at once (the text of all: 20 MiB)
_enc = encode_basestring_ascii


def chunks(obj: Any) -> Iterator[str]:
    """The text of json.dumps(obj, indent=2), in pieces."""
    return _value(obj, 0)


def _value(obj: Any, level: int) -> Iterator[str]:
    kind = type(obj)
    if kind is str:
        yield _enc(obj)
    elif kind is dict and obj and all(type(k) is str for k in obj):
        inner = "\n" + _INDENT * (level + 1)
        if all(type(v) is str for v in obj.values()):  # {name: behaviour} of a component
            yield from _joined((_enc(k) + ": " + _enc(v) for k, v in obj.items()), "{", inner)
        else:
            opening = "{"
            for key, value in obj.items():
                yield opening + inner + _enc(key) + ": "
                opening = ","
                yield from _value(value, level + 1)
        yield "\n" + _INDENT * level + "}"
    elif kind is list and obj:
        inner = "\n" + _INDENT * (level + 1)
        if all(type(x) is str for x in obj):  # the modules and links of a component
            yield from _joined(map(_enc, obj), "[", inner)
        else:
            opening = "["
            for value in obj:
                yield opening + inner
                opening = ","
                yield from _value(value, level + 1)
        yield "\n" + _INDENT * level + "]"
    else:  # a number, None, an empty or unusual container: as json.dumps does
        yield json.dumps(obj, indent=2).replace("\n", "\n" + _INDENT * level)


def _joined(items: Iterator[str], opening: str, inner: str) -> Iterator[str]:
    """Encoded items, each on its own line after `inner`, `_SLICE` of them a piece."""
    between = "," + inner
    while part := list(islice(items, _SLICE)):
        yield opening + inner + between.join(part)
        opening = ","

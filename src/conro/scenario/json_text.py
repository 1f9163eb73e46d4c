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
        yield encode_basestring_ascii(obj)
    elif kind is dict and obj and all(type(k) is str for k in obj):
        yield from _dict(obj, level)
    elif kind is list and obj:
        if all(type(x) is str for x in obj):
            inner = "\n" + _INDENT * (level + 1)
            between = "," + inner
            for k in range(0, len(obj), _SLICE):
                part = obj[k : k + _SLICE]
                yield ("[" if k == 0 else ",") + inner + between.join(map(_enc, part))
            yield "\n" + _INDENT * level + "]"
        else:
            yield from _list(obj, level)
    else:  # a number, None, an empty or unusual container: as json.dumps does
        text = json.dumps(obj, indent=2)
        yield text.replace("\n", "\n" + _INDENT * level) if level else text


def _dict(obj: dict[str, Any], level: int) -> Iterator[str]:
    inner = "\n" + _INDENT * (level + 1)
    if all(type(v) is str for v in obj.values()):  # {name: behaviour} of a big component
        between = "," + inner
        items = iter(obj.items())
        opening = "{"
        while part := list(islice(items, _SLICE)):
            text = between.join(_enc(key) + ": " + _enc(value) for key, value in part)
            yield opening + inner + text
            opening = ","
    else:
        first = True
        for key, value in obj.items():
            yield ("{" if first else ",") + inner + encode_basestring_ascii(key) + ": "
            first = False
            yield from _value(value, level + 1)
    yield "\n" + _INDENT * level + "}"


def _list(obj: list[Any], level: int) -> Iterator[str]:
    inner = "\n" + _INDENT * (level + 1)
    first = True
    for value in obj:
        yield ("[" if first else ",") + inner
        first = False
        yield from _value(value, level + 1)
    yield "\n" + _INDENT * level + "]"

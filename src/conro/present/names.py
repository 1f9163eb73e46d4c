"""Module names as a person reads them: m2 before m10, long lists shortened."""

import re
from collections.abc import Iterable

_DIGITS = re.compile(r"(\d+)")


def natural_key(name: str) -> list[int | str]:
    """Sort key that orders the numbers inside names by value: m1, m2, ..., m10."""
    return [int(part) if part.isdigit() else part for part in _DIGITS.split(name)]


def natural(names: Iterable[str]) -> list[str]:
    return sorted(names, key=natural_key)


def module_list(names: Iterable[str], most: int = 8) -> str:
    """'m1 m2 m3', or 'm1 … m10 (10)' when there are more than `most` names."""
    names = list(names)
    if len(names) <= most:
        return " ".join(natural(names))
    # The ends only: a sort would keep a key list per name alive at once, and a hundred
    # thousand of them start a full collection of everything the run made (1.8 s).
    # One pass, each key made once; of equal keys, the first is first and the last last
    # (as sorted).
    keys = map(natural_key, names)
    low = high = next(keys)
    first = last = names[0]
    for name, key in zip(names[1:], keys, strict=True):
        if key < low:
            low, first = key, name
        elif key >= high:
            high, last = key, name
    return f"{first} … {last} ({len(names)})"

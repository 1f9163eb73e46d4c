"""`conro scenarios`: the scenarios that ship with conro (the paper's experiments), one line
each, and where they are; `conro run NAME` runs one by its name."""

import argparse
from importlib import resources
from pathlib import Path

LONGEST = 90


def folder() -> Path:
    return Path(str(resources.files("conro.data").joinpath("scenarios")))


def shipped(name: str) -> Path | None:
    """The path of the shipped scenario `name` (with or without .yaml), or None."""
    path = folder() / (name if name.endswith(".yaml") else name + ".yaml")
    return path if "/" not in name and path.is_file() else None


def describe(path: Path) -> str:
    """The first sentence of the comment the file opens with."""
    words = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        words.append(line.lstrip("#").strip())
    text = " ".join(words).split(". ")[0].rstrip(".")
    while len(text) > LONGEST and (", " in text or ": " in text):  # keep to one line
        text = text[: max(text.rfind(", "), text.rfind(": "))]
    return text


def run(args: argparse.Namespace) -> int:
    paths = sorted(folder().glob("*.yaml"))
    width = max(len(p.stem) for p in paths)
    for p in paths:
        print(f"{p.stem:<{width}}  {describe(p)}")
    print(f"\nin {folder()}/; run one with `conro run NAME` (e.g. conro run {paths[0].stem})")
    return 0

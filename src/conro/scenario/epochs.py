"""The observer's account of a run: epochs, components, what each agreed and did.

An epoch is the interval between two topology changes (or the start and the end of the
run), with the links present during it (sorted, male end first).  Its components are
those of the graph of live modules and present links; for each: the agreed task and gait
(None unless every module holds the same finished tree), each module's behaviour, when the
last of them started in step, and the frames its modules sent during the epoch.  Only the
observer has this global view; the controllers never do.
"""

from collections.abc import Iterable, Sequence
from typing import Any, cast

from ..core.negotiation import DONE
from ..core.ports import NAMES
from ..core.rules import RuleTable
from ..core.tasks import task_name
from ..model import graph
from ..sim.world import World


def components(world: World) -> list[list[int]]:
    """Sorted lists of names of the connected components of live modules."""
    peer, names = world.peer, world.names
    # live: alive and in the robot, one flag a module (one pass, not a call per end)
    live = bytes(a & p for a, p in zip(world.alive, world.present, strict=True))

    def neighbours(j: int) -> list[int]:
        return [q >> 2 for q in peer[j * 4 : j * 4 + 4] if q >= 0 and live[q >> 2]]

    live_ones = (i for i in range(len(names)) if live[i])
    name = names.__getitem__
    out = [sorted(comp, key=name) for comp in graph.components(live_ones, neighbours)]
    out.sort(key=lambda comp: list(map(name, comp)))
    return out


def describe(world: World, comp: Sequence[int], rules: RuleTable) -> dict[str, Any]:
    """What the component agreed on and does now: a dict of the result file's fields."""
    names, ctl = world.names, world.ctl
    negs = [ctl[i].neg for i in comp]
    agreed = (
        all(n is not None and n.state == DONE for n in negs) and len({n.key for n in negs}) == 1
    )
    entry: dict[str, Any] = {
        "modules": list(map(names.__getitem__, comp)),
        "task": None,
        "gait": None,
        "behaviors": {},
        "converged_at": None,
    }
    if not agreed:
        return entry
    entry["task"] = task_name(negs[0].task)
    entry["gait"] = rules.gaits[negs[0].gait]
    started = world.obs.started
    behaviours, titles = entry["behaviors"], [b[0] for b in rules.behaviours]
    last: float | None = None
    for i in comp:
        t, index = started(i)
        behaviours[names[i]] = titles[index] if index is not None else None
        if t is not None:
            last = t if last is None or t > last else last
    if None not in behaviours.values():
        entry["converged_at"] = round(cast(float, last), 6)  # every module has started
    return entry


class EpochLog:
    """Closes an epoch before every topology change and at the end of the run."""

    def __init__(self, world: World, rules: RuleTable, texts: Iterable[str] = ()) -> None:
        """texts: the scenario's link texts, as its file spells them (_links shares them)."""
        self.world = world
        self.rules = rules
        self.texts = texts if isinstance(texts, Sequence) else list(texts)
        self.epochs: list[dict[str, Any]] = []
        self.start = 0.0
        self.sent_at_start = world.sent_by[:]  # (a copy: an array, 4 bytes a module)
        world.before_change = self._close

    def _close(self, world: World, t: float, final: bool = False) -> None:
        if t <= self.start and not (final and not self.epochs):
            return  # several changes at one instant make one boundary
        comps = []
        for comp in components(world):
            entry = describe(world, comp, self.rules)
            before, sent = self.sent_at_start, world.sent_by
            known = len(before)  # (a module added since has sent everything this epoch)
            entry["messages"] = sum(sent[i] - (before[i] if i < known else 0) for i in comp)
            entry.update(world.motion(comp, self.start, t, entry["converged_at"]))
            comps.append(entry)
        self.epochs.append(
            {
                "start": round(self.start, 6),
                "end": round(t, 6),
                "links": _links(world, sorted(self.texts)),  # (sorted here: not kept)
                "components": comps,
            }
        )
        self.start = t
        self.sent_at_start = world.sent_by[:]  # (a copy: an array, 4 bytes a module)

    def finish(self, t: float) -> list[dict[str, Any]]:
        self._close(self.world, t, final=True)
        return self.epochs


def _links(world: World, known: Sequence[str] = ()) -> list[str]:
    """The links present now, as text written male end first, sorted.  A text the
    scenario's file spelled the same way (`known`: its link texts, sorted) is the file's
    string itself: a big robot's result then holds no second copy of each (64 bytes a
    link), nor ever all of them at once."""
    names, peer, present = world.names, world.peer, world.present
    # Module by module in the world's order (the file's, then any added), each one's male
    # ends f, l, r: when the file lists its modules in name order, that is the texts' own
    # sorted order (a name is followed by ".", which sorts before any other character of
    # a name but a few punctuation marks).  Whatever another order leaves unsorted is
    # sorted at the end (and may then miss its file's string: only the sharing depends on
    # the order, never the result).
    out = []
    k, nk = 0, len(known)
    for i, name in enumerate(names):
        if present[i]:
            for c in (3, 1, 2):
                q = peer[i * 4 + c]
                if q >= 0:
                    text = f"{name}.{NAMES[c]}-{names[q >> 2]}.b"
                    while k < nk and known[k] < text:
                        k += 1
                    if k < nk and known[k] == text:
                        text = known[k]
                    out.append(text)
    if any(out[j] > out[j + 1] for j in range(len(out) - 1)):
        out.sort()
    return out

"""What a host adds to the world: the modules' bodies, or none.

`World` is the protocol's runtime, the same for every host: the controllers, the event
engine, link delivery and timing, probing, the link table and the observer.  What differs
between hosts (where modules are, whether a joint moves anything, which connector a DOCK
reaches, what time is) sits behind a `Body`, which the world holds and calls at fixed
moments.  The simulator's body is `KinematicBody`: no geometry, nothing moves, docking
by the scenario's `contacts`; the physics host's is `conro.physics.body.MujocoBody`.

Ports are numbered as in the world: port i*4+c is connector c of module number i.
"""

from collections.abc import Callable, Collection
from typing import TYPE_CHECKING, Any, Literal, Protocol

if TYPE_CHECKING:
    from .world import World

# How a link comes about: the starting robot's, a hand's (a scenario's attach or the links
# of an added module), or a module's own DOCK.
How = Literal["start", "hand", "dock"]


class Body(Protocol):
    """The host interface: the world calls these, and nothing else, on its body.

    None of them may schedule events or draw from the world's random numbers: the
    protocol's timing is the world's alone, whatever the host."""

    def bind(self, world: "World") -> None:
        """First of all, before the starting robot is built: the world this body serves
        (its names, index, peer, present and alive are the body's to read, not write)."""

    def built(self) -> None:
        """The starting robot (every module and link given to the world) is complete."""

    def new_module(self, i: int, name: str, start: bool) -> None:
        """Module `name` becomes module number i (start: it is part of the starting robot;
        else a scenario adds it).  Called before the world records it, so the body may
        refuse it with ValueError; the world's arrays do not hold module i yet."""

    def attach(self, male: int, female: int, how: How) -> None:
        """A link between two free ports (male: a front connector's port; female: a back
        connector's) is about to be made; the world's peer table does not show it yet."""

    def detach(self, male: int, female: int) -> None:
        """The link between these ports is about to be cut (still in the peer table)."""

    def dock_partner(self, i: int, c: int) -> tuple[int, int] | None:
        """(module number, connector) that a DOCK on connector c of module i reaches
        now, or None.  The world then checks it is free, alive and of the other sex."""

    def joint(self, i: int, t: float, joint: int, step: int) -> None:
        """Module i's JOINT action at time t: set `joint` (PITCH or YAW) to `step`."""

    def remove(self, i: int) -> None:
        """Module i was taken away by the scenario (its links are already cut)."""

    def fail(self, i: int) -> None:
        """Module i failed: its controller is dead, its latches hold."""

    def run(self, until: float, events: Callable[[float], int]) -> int:
        """Advance to `until`: call events(t) to handle every event up to time t, as
        often as the host's own clock needs (once, or after each physics period), and
        return the sum of what those calls returned."""
        ...

    def motion(
        self, comp: Collection[int], start: float, end: float, converged_at: float | None
    ) -> dict[str, Any]:
        """Result fields on how a component (module numbers) moved from start to end."""
        ...


class KinematicBody:
    """The simulator's body: no geometry and nothing that moves.  A DOCK reaches what the
    world's `contacts` (a plan's `to:`) say it does, standing for docking guidance."""

    def bind(self, world: "World") -> None:
        self.world = world

    def built(self) -> None:
        pass

    def new_module(self, i: int, name: str, start: bool) -> None:
        pass

    def attach(self, male: int, female: int, how: How) -> None:
        pass

    def detach(self, male: int, female: int) -> None:
        pass

    def dock_partner(self, i: int, c: int) -> tuple[int, int] | None:
        w = self.world
        other = w.contacts.get((w.names[i], c))
        if other is None:
            return None
        j = w.index.get(other[0])
        return None if j is None else (j, other[1])

    def joint(self, i: int, t: float, joint: int, step: int) -> None:
        pass  # observed by the world; there is no body to move

    def remove(self, i: int) -> None:
        pass

    def fail(self, i: int) -> None:
        pass

    def run(self, until: float, events: Callable[[float], int]) -> int:
        return events(until)

    def motion(
        self, comp: Collection[int], start: float, end: float, converged_at: float | None
    ) -> dict[str, Any]:
        return {"displacement_m": None}


__all__ = ["Body", "How", "KinematicBody"]

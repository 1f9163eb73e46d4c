"""What a host adds to the world: the modules' bodies, or none.

`World` is the protocol's runtime, the same for every host: the controllers, the event
engine, link delivery and timing, probing, the link table and the observer.  What differs
between hosts (where modules are, how a joint moves them, which connector a DOCK
reaches, what a docking receiver senses, what time is) sits behind a `Body`, which the
world holds and calls at fixed moments.  The simulator's body is `KinematicBody`
(kinematic.py: forward kinematics, no dynamics); the physics host's is
`conro.physics.body.MujocoBody`.  Both dock by the same capture rule and sense by the
same infrared model, from their own poses: no host is told where a DOCK will land.

Ports are numbered as in the world: port i*4+c is connector c of module number i.
"""

from collections.abc import Callable, Collection
from typing import TYPE_CHECKING, Any, Literal, Protocol

from .kinematic import KinematicBody  # the simulator's body, under its old address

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

    def sense(self, i: int, c: int) -> tuple[int, int, int] | None:
        """What the docking (infrared) receiver of connector c of module i senses now of
        the free partner emitters around: None, or (strength 0..255, horizontal and
        vertical bearing steps; positive: the emitter is to the left, above).  A body
        draws its noise from random numbers of its own, seeded from the world's seed."""
        ...

    def joint(self, i: int, t: float, joint: int, step: int) -> bool:
        """Module i's JOINT action at time t: set `joint` (PITCH or YAW) to `step`.
        False: the body refused the motion (it would drive a module through another)
        and the joint stays where it was."""
        ...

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


__all__ = ["Body", "How", "KinematicBody"]

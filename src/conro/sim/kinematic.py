"""The simulator's body: modules with geometry and no dynamics (sim.body.Body).

Every module's pose follows from its joints and its links: forward kinematics
(conro.kinematics.fk) over each piece from the piece's anchor (pieces.py).  A JOINT sets
the joint at once (no servo speed, no gravity); a DOCK captures by the rule every host uses
(conro.kinematics.capture) and a SENSE reads the infrared model (conro.kinematics.infrared)
from those poses.

* The starting robot lies flat, each piece at y = (its lowest module number) metres, so
  that pieces are apart; a starting loop is closed by the `close` function given (the
  scenario runner passes the planner's inverse kinematics) when it can be, else its
  joints stay straight and the loop is laid out over a spanning tree: its closing links
  are then only links.
* Lazy: poses are computed when a DOCK, a SENSE or a collision check asks, and kept
  until a joint or a link of the piece changes, so that JOINT stays O(1) on big robots.
* Collisions: in a piece of at most COLLIDE_LIMIT modules that has no loop, a joint
  motion whose end pose would put one of its modules' boxes into another's
  (kinematics.collide) is refused: the joint stays where it was, as a stalled servo
  does, and keeps its target: it is tried again whenever another joint of its piece moves
  or the piece's links change, and goes there once nothing is in the way (only end poses
  are checked: a joint jumps to its target).  Bigger pieces, and loops
  (whose tree layout is not where the modules are once the joints move), are not
  checked.  Nor are two pieces against each other: with no forces, one cannot push the
  other away as it would (a snake just cut would stall against its other half), so
  they may overlap.
* A hand (a scenario's attach, an added module's links) moves the smaller piece to
  where the link puts it, as the physics host's hand does; a dock between two pieces
  does the same (the connectors were within the capture distance: a small step).
* A DOCK or a SENSE looks at every free connector of the world, as the physics host
  does: O(modules), and the kinematics of every piece not cached.

`mm` is the module's dimensions (kinematics.frames.Dimensions, e.g. a physics
ModuleModel: the scenario runner passes it); without it, the default ModuleModel is
imported when first needed (sim does not depend on physics at import time).
"""

from __future__ import annotations

import math
import random
from array import array
from collections.abc import Callable, Collection, Iterator
from typing import TYPE_CHECKING, Any, cast

from ..core.joints import DEG_PER_STEP, STEP_STRAIGHT
from ..core.ports import B
from ..core.rng import derive_seed
from ..kinematics.receiver import Infrared
from .pieces import Link, Piece, adjacency, links, reach, tree_path

# The geometry (numpy) is imported where poses are first needed: a run that never docks,
# senses or checks a collision does not load it (a third of the imports' memory: 18 MiB).
if TYPE_CHECKING:
    from ..kinematics.fk import Poses
    from ..kinematics.frames import ConnectorPose, Dimensions, Transform
    from .body import How
    from .world import World

COLLIDE_LIMIT = 64  # modules: bigger pieces are not checked for collisions (O(1) joints)
CLOSE_LIMIT = 64  # modules: bigger starting loops are not closed by inverse kinematics
_RAD_PER_STEP = math.radians(DEG_PER_STEP)  # core.joints.step_to_deg, in radians, inline
IR_SALT = 0x1ED  # a body's own random numbers (infrared noise), from the scenario seed

# close(mm, links, anchor, anchor pose) -> {module: (pitch, yaw) radians} or None
Closer = Callable[["Dimensions", list[Link], int, "Transform"], dict[int, tuple[float, ...]] | None]
Candidate = tuple[tuple[int, int], int, "ConnectorPose"]  # ((module, c), c, pose)


def _default_model() -> Dimensions:
    from ..physics.model import ModuleModel  # lazily: the physics layer is above sim

    return ModuleModel()


def _forward(
    mm: Dimensions,
    links: list[Link],
    angles: dict[int, tuple[float, float]],
    roots: dict[int, Transform],
) -> Poses:
    """kinematics.fk.forward over module numbers (it takes any keys; its types say names)."""
    from ..kinematics.fk import forward

    return forward(mm, cast(Any, links), cast(Any, angles), cast(Any, roots))


def free_partners(
    world: World, i: int, c: int, connector: Callable[[int, int], ConnectorPose]
) -> Iterator[Candidate]:
    """Free connectors of the other kind on present, alive modules other than i: what a
    DOCK or a SENSE on connector c of module i may find (every host asks the same)."""
    present, alive, peer = world.present, world.alive, world.peer
    kinds = (1, 2, 3) if c == B else (B,)
    for j in range(len(world.names)):
        if j == i or not (present[j] and alive[j]):
            continue
        for cj in kinds:
            if peer[j * 4 + cj] < 0:
                yield (j, cj), cj, connector(j, cj)


class KinematicBody:
    def __init__(
        self,
        mm: Dimensions | None = None,
        ir: Infrared | None = None,
        close: Closer | None = None,
    ) -> None:
        self._mm = mm
        self.ir = ir if ir is not None else Infrared()
        self.close = close
        self.angles = array("d")  # (pitch, yaw) of each module, radians as commanded
        self.piece: list[Piece] = []  # module number -> its piece
        # joint (2 * module + joint) -> the angle its stalled servo still turns towards
        self.stalled: dict[int, float] = {}
        # The link attach() is making: the world's peer table shows it only once attach()
        # returns, while the stalled servos it lets go compute the joined piece's poses.
        self._making: Link | None = None

    @property
    def mm(self) -> Dimensions:
        if self._mm is None:
            self._mm = _default_model()
        return self._mm

    # -- building ------------------------------------------------------------------------
    def bind(self, world: World) -> None:
        self.world = world
        self.rng = random.Random(derive_seed(world.seed, IR_SALT))

    def built(self) -> None:
        """Close the starting loops (before any joint is commanded)."""
        if self.close is None:
            return
        seen: set[int] = set()
        for p in self.piece:
            if id(p) in seen:
                continue
            seen.add(id(p))
            if p.nlinks >= len(p.members) and len(p.members) <= CLOSE_LIMIT:
                own = links(p.members, self.world.peer)
                q = self.close(self.mm, own, p.anchor, self._anchor_pose(p))
                for m, (pitch, yaw) in (q or {}).items():
                    self.angles[2 * m] = pitch
                    self.angles[2 * m + 1] = yaw
                p.poses = None

    def new_module(self, i: int, name: str, start: bool) -> None:
        self.angles.extend((0.0, 0.0))
        self.piece.append(Piece(i, None))

    def attach(self, male: int, female: int, how: How) -> None:
        p, q = self.piece[male >> 2], self.piece[female >> 2]
        if p is not q:
            # the bigger piece stays where it is and takes the other in (union by size);
            # on a tie the male side's stays, as the physics host's hand moves the female's
            if len(p.members) < len(q.members):
                p, q = q, p
            if how == "start":  # nothing is placed yet: anchor at the lowest number
                p.anchor = min(p.anchor, q.anchor)
            for m in q.members:
                self.piece[m] = p
            p.members += q.members
            p.nlinks += q.nlinks
        p.nlinks += 1
        p.settle(COLLIDE_LIMIT)
        if self.stalled:
            self._making = (male >> 2, male & 3, female >> 2)
            try:
                self._unstall(p)
            finally:
                self._making = None

    def detach(self, male: int, female: int) -> None:
        """(Called while the world's peer table still holds the link.)"""
        i, c, j = male >> 2, male & 3, female >> 2
        cut = (i, c, j)
        p = self.piece[i]
        p.nlinks -= 1
        held = links(p.members, self.world.peer)
        rest = [x for x in held if x != cut]
        adj = adjacency(rest)
        side = reach(j, adj)
        if i in side:  # a loop's link: the piece holds together
            p.settle(COLLIDE_LIMIT)
            if self.stalled:
                self._unstall(p)
            return
        part, end = (reach(i, adj), i) if p.anchor in side else (side, j)
        # the part cut off is anchored at its end of the link, where it is just now
        if p.poses is not None:
            pose = p.poses.back[end]
        else:
            pose = self._back_via_tree(p, held, end)
        q = Piece(end, pose)
        q.members = sorted(part)
        q.nlinks = sum(1 for x in rest if x[0] in part)
        for m in part:
            self.piece[m] = q
        p.members = [m for m in p.members if m not in part]
        p.nlinks -= q.nlinks
        p.settle(COLLIDE_LIMIT)
        q.settle(COLLIDE_LIMIT)
        if self.stalled:
            self._unstall(p)
            self._unstall(q)

    def _back_via_tree(self, p: Piece, held: list[Link], m: int) -> Transform:
        """Module m's back frame by forward kinematics along the tree path only."""
        path = tree_path(p.anchor, held, m)
        mods = {p.anchor} | {x for a, _, b in path for x in (a, b)}
        poses = _forward(self.mm, path, self._angles(mods), {p.anchor: self._anchor_pose(p)})
        return poses.back[cast(Any, m)]

    def remove(self, i: int) -> None:
        self.fail(i)  # its links are cut already: it is a piece of its own, absent

    def fail(self, i: int) -> None:
        # its latches hold and its joints stay where they are: a dead servo turns no more
        self.stalled.pop(2 * i, None)
        self.stalled.pop(2 * i + 1, None)

    # -- geometry ------------------------------------------------------------------------
    def _anchor_pose(self, p: Piece) -> Transform:
        if p.pose is None:
            from ..kinematics.frames import flat_pose

            p.pose = flat_pose(self.mm, 0.0, float(p.anchor))
        return p.pose

    def _angles(self, modules: Collection[int]) -> dict[int, tuple[float, float]]:
        """{module: (pitch, yaw)} as the servos reach them: clipped to the joint range."""
        lim = math.radians(self.mm.joint_range)
        a = self.angles
        return {
            m: (max(-lim, min(lim, a[2 * m])), max(-lim, min(lim, a[2 * m + 1]))) for m in modules
        }

    def _poses(self, p: Piece) -> Any:
        if p.poses is None:
            roots = {p.anchor: self._anchor_pose(p)}
            own = links(p.members, self.world.peer)
            if self._making is not None:  # in links()'s order: by male module, connector
                own = sorted([*own, self._making])
            p.poses = _forward(self.mm, own, self._angles(p.members), roots)
        return p.poses

    def connector(self, i: int, c: int) -> ConnectorPose:
        """(point, outward normal, up) of connector c of module number i, in the world."""
        return self._poses(self.piece[i]).connector(i, c)

    def dock_partner(self, i: int, c: int) -> tuple[int, int] | None:
        from ..kinematics.capture import dock_partner

        return dock_partner(
            self.mm, c, self.connector(i, c), free_partners(self.world, i, c, self.connector)
        )

    def sense(self, i: int, c: int) -> tuple[int, int, int] | None:
        from ..kinematics.infrared import sense

        emitters = ((cj, pose) for _, cj, pose in free_partners(self.world, i, c, self.connector))
        got = sense(self.ir, c, self.connector(i, c), emitters, self.rng)
        return None if got is None else (got.strength, got.horizontal, got.vertical)

    # -- joints --------------------------------------------------------------------------
    def joint(self, i: int, t: float, joint: int, step: int) -> bool:
        """Set the joint; False (and the joint unchanged, its target kept) if the motion
        is refused."""
        # The hot path of big robots: O(1), the kinematics left for when they are asked.
        k = 2 * i + joint
        new = (step - STEP_STRAIGHT) * _RAD_PER_STEP
        stalled = self.stalled
        if stalled:
            stalled.pop(k, None)  # a new target replaces the one it stalled on
        if new == self.angles[k]:
            return True
        if not self._turn(k, new):
            stalled[k] = new
            return False
        if stalled:
            self._unstall(self.piece[i])
        return True

    def _turn(self, k: int, new: float) -> bool:
        """Turn joint k to `new` unless that drives a module of its piece into another."""
        angles = self.angles
        old = angles[k]
        angles[k] = new
        p = self.piece[k >> 1]
        if not p.checked:
            p.poses = None
            return True
        before = p.poses
        p.poses = None
        hits = self._hits(p)
        if hits:
            after = p.poses
            angles[k], p.poses = old, before
            if hits - self._hits(p):  # it drives a module into another: refused
                return False
            angles[k], p.poses = new, after
        return True

    def _unstall(self, p: Piece) -> None:
        """Something of piece p moved: its stalled servos try their targets again (in
        joint order, until none gets further)."""
        moved = True
        while moved:
            moved = False
            for k in sorted(self.stalled):
                if self.piece[k >> 1] is p and self._turn(k, self.stalled[k]):
                    del self.stalled[k]
                    moved = True

    def _hits(self, p: Piece) -> set[tuple[int, int]]:
        """Pairs of overlapping modules of piece p (poses of now)."""
        from ..kinematics.collide import collisions

        mods: Any = sorted(p.members)  # module numbers for names, as in _forward
        pairs: Any = collisions(self.mm, self._poses(p), mods)
        return set(pairs)

    # -- the clock and results -----------------------------------------------------------
    def run(self, until: float, events: Callable[[float], int]) -> int:
        return events(until)

    def motion(
        self, comp: Collection[int], start: float, end: float, converged_at: float | None
    ) -> dict[str, Any]:
        return {"displacement_m": None}


__all__ = ["COLLIDE_LIMIT", "IR_SALT", "Closer", "KinematicBody", "free_partners"]

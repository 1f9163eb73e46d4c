"""The planner: undocks, joint motions and docks that take a robot to a goal configuration.

A best-first search over link sets.  From each state the module given the task (the
origin) can have any link of its own piece undocked that the goal does not keep, and any
goal link made whose two connectors are free: inside the origin's piece by bending joints
until the link's connectors meet (a loop closure: inverse kinematics, flat on the floor
first, then in three dimensions), or between the origin's piece and another one by a
docking approach (plan.approach).  What leaves the origin's piece is out of reach for the
rest of the plan, so a state that strands a change there is dropped.  Every candidate pose
keeps to the joint range and the floor, and neither it nor the way there (checked at a
few points between) drives a module through another.
"""

import heapq
import itertools
import math
from collections import deque
from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import Any, cast

import numpy as np

from ..core.joints import deg_to_step, step_to_deg
from ..core.ports import NAMES, B
from ..kinematics.capture import meets
from ..kinematics.collide import collisions, lowest_point
from ..kinematics.fk import Link, Poses, forward
from ..kinematics.frames import Dimensions, Transform, flat_pose
from ..model.configuration import Configuration
from ..model.graph import component, components
from ..physics.model import ModuleModel
from .approach import feasible
from .ik import Joint, close_loops
from .steps import Approach, Dock, Motion, Path, Pose, Step, Target, Undock

Links = frozenset[Link]
Angles = dict[str, tuple[float, ...]]  # {module: (pitch, yaw)} in radians
End = tuple[str, str]  # (module, connector letter)

COST = {"undock": 1.0, "dock": 2.0, "approach": 8.0}
PLAN_SPEED = 20.0  # degrees per second of the planned joint motions (gentle: they drag)
CLOSED = 1e-4  # metres (and weighted radians) of residual for a loop to count as closed
BETWEEN = (0.25, 0.5, 0.75)  # fractions of a motion checked for collisions
FLOOR = -0.002  # metres: how far a box corner may sink into the floor
MAX_STATES = 400


class PlanError(ValueError):
    """No plan: the message says why."""


def _links(cfg: Configuration) -> Links:
    return frozenset((x[0], x.male_index, x[2]) for x in cfg.iter_links())


def text(link: Link) -> str:
    a, c, b = link
    return f"{a}.{NAMES[c]}-{b}.b"


def _adjacency(modules: Iterable[str], links: Iterable[Link]) -> dict[str, list[str]]:
    adj: dict[str, list[str]] = {m: [] for m in modules}
    for a, _, b in links:
        adj[a].append(b)
        adj[b].append(a)
    return adj


def pieces(modules: Iterable[str], links: Iterable[Link]) -> list[set[str]]:
    adj = _adjacency(modules, links)
    return [set(comp) for comp in components(adj, adj.__getitem__)]


def piece_of(modules: Iterable[str], links: Iterable[Link], m: str) -> set[str]:
    """The piece that holds m (one walk from m, not all of them)."""
    return component(m, _adjacency(modules, links).__getitem__)


def route(links: Iterable[Link], origin: str, target: str) -> Path | None:
    """Connector letters from `origin` to `target` over `links`, or None."""
    hops: dict[str, list[tuple[str, str]]] = {}
    for a, c, b in links:
        hops.setdefault(a, []).append((NAMES[c], b))
        hops.setdefault(b, []).append(("b", a))
    prev: dict[str, tuple[str, str] | None] = {origin: None}
    queue = deque([origin])
    while queue:
        here = queue.popleft()
        if here == target:
            out = []
            while (back := prev[here]) is not None:
                here, letter = back
                out.append(letter)
            return tuple(reversed(out))
        for letter, there in sorted(hops.get(here, ())):
            if there not in prev:
                prev[there] = (here, letter)
                queue.append(there)
    return None


def free(links: Iterable[Link], m: str, c: int) -> bool:
    return not any((a == m and cc == c) or (c == B and b == m) for a, cc, b in links)


class State:
    __slots__ = ("links", "angles", "poses")

    def __init__(self, links: Links, angles: Angles, poses: Poses) -> None:
        self.links = links
        self.angles = angles
        self.poses = poses


Outcome = tuple[State, list[Step]] | tuple[None, str]  # (new state, steps) or (None, reason)


def start_state(mm: ModuleModel, robot: Configuration, origin: str) -> State:
    """The robot laid flat, each piece beside the last; loops closed if the joints can."""
    links = _links(robot)
    poses = Poses(mm)
    angles: Angles = {}
    y = 0.0
    for piece in pieces(robot.modules, links):
        own = [x for x in links if x[0] in piece]
        backed = {b for _, _, b in own}
        root = origin if origin in piece else min(piece - backed or piece)
        part = forward(mm, own, {}, {root: flat_pose(mm, 0.0, y)})
        if part.loops:
            closed = close_piece(mm, own, root, part.back[root])
            if closed is not None:
                q, part = closed
                angles.update(q)
        poses.back.update(part.back)
        poses.front.update(part.front)
        y += 1.0  # pieces a metre apart
    return State(links, angles, poses)


def close_piece(
    mm: Dimensions, links: Sequence[Link], root: str, pose: Transform
) -> tuple[dict[str, tuple[float, ...]], Poses] | None:
    """(angles, poses) that close the loops of the piece of `links` lying flat, its yaw
    joints alone bent (from an even turn each), or None if they cannot."""
    piece = {m for a, _, b in links for m in (a, b)} | {root}
    turn = {m: (0.0, 2 * math.pi / len(piece)) for m in piece}
    q, poses, err = close_loops(mm, links, turn, root, pose, _joints(piece, 1))
    return (q, poses) if err < CLOSED else None


def loop_closer(
    mm: Dimensions, links: list[tuple[int, int, int]], root: int, pose: Transform
) -> dict[int, tuple[float, ...]] | None:
    """close_piece's angles alone, over module numbers (the planner's code takes any
    keys; its types say names): the simulator's way to close a starting loop
    (sim.kinematic.Closer), as start_state closes the planner's."""
    closed = close_piece(mm, cast(Any, links), cast(Any, root), pose)
    return None if closed is None else cast(Any, closed[0])


def _joints(piece: Iterable[str], kinds: int) -> list[Joint]:
    return [(m, j) for m in sorted(piece) for j in ((1,) if kinds == 1 else (0, 1))]


class Planner:
    def __init__(
        self, mm: ModuleModel, robot: Configuration, goal: Configuration, origin: str
    ) -> None:
        self.mm = mm
        self.modules = robot.modules
        self.origin = origin
        self.start_links = _links(robot)
        self.goal = _links(goal)
        # (links, kind, link) -> (state or None, steps or reason)
        self.tried: dict[tuple[Links, str, Link], Outcome] = {}
        self.reasons: dict[Link, str] = {}

    # -- moves -------------------------------------------------------------------------
    def moves(self, s: State) -> Iterator[tuple[str, Link]]:
        home = piece_of(self.modules, s.links, self.origin)
        for link in sorted(s.links - self.goal):
            if link[0] in home:
                yield "undock", link
        for link in sorted(self.goal - s.links):
            a, c, b = link
            if not (free(s.links, a, c) and free(s.links, b, B)):
                continue
            if a in home and b in home:
                yield "dock", link
            elif a in home or b in home:
                yield "approach", link

    def apply(self, s: State, kind: str, link: Link) -> Outcome:
        """(new state, steps) or (None, reason)."""
        key = (s.links, kind, link)
        if key not in self.tried:
            self.tried[key] = getattr(self, "_" + kind)(s, link)
        return self.tried[key]

    def _actor(self, s: State, link: Link) -> tuple[End, Path, End]:
        """The end of `link` nearer the origin (the male end on a tie): (module, letter)."""
        a, c, b = link
        ends = [(a, NAMES[c]), (b, "b")]
        reach = [route(s.links, self.origin, m) for m, _ in ends]
        options = [(len(r), k) for k, r in enumerate(reach) if r is not None]
        _, k = min(options)
        return ends[k], cast(Path, reach[k]), ends[1 - k]

    def _target(self, module: str, letter: str) -> Target:
        path = route(self.start_links, self.origin, module)
        if path is None:
            raise PlanError(
                f"{module} cannot be named by a path from {self.origin} on the robot as it is"
            )
        return Target(module, letter, path)

    def _undock(self, s: State, link: Link) -> Outcome:
        (m, letter), path, _ = self._actor(s, link)
        links = s.links - {link}
        steps: list[Step] = [Undock(path, letter, m)]
        return State(links, s.angles, s.poses), steps

    def _dock(self, s: State, link: Link) -> Outcome:
        mm = self.mm
        home = piece_of(self.modules, s.links, self.origin)
        own = [x for x in s.links if x[0] in home] + [link]
        anchor = self.origin
        pose = s.poses.back[anchor]
        cycle = self._cycle(s.links, link)
        k = len(cycle)
        tries: list[tuple[int, dict[str, tuple[float, ...]]]] = []
        for kinds in (1, 2):
            seeds = [dict(s.angles)]
            for sign in (1, -1):
                j = 1 if kinds == 1 else 0
                seed = dict(s.angles)
                for m in cycle:
                    p, y = seed.get(m, (0.0, 0.0))
                    bend = sign * 2 * math.pi / k
                    seed[m] = (p, y + bend) if j == 1 else (p + bend, y)
                seeds.append(seed)
            for seed in seeds:
                tries.append((kinds, seed))
        why = "the joints cannot bend far enough to bring the two connectors together"
        for kinds, seed in tries:
            q, poses, err = close_loops(mm, own, seed, anchor, pose, _joints(home, kinds))
            if err > CLOSED:
                continue
            q = {m: q.get(m, (0.0, 0.0)) for m in home}
            problem = self._check_motion(s, home, own, q, link)
            if problem:
                why = problem
                continue
            angles = dict(s.angles, **q)
            new = Poses(mm)
            new.back = dict(s.poses.back, **poses.back)
            new.front = dict(s.poses.front, **poses.front)
            steps: list[Step] = [self._motion(s, home, q)] if self._moved(s, home, q) else []
            (m, letter), path, (pm, pl) = self._actor(s, link)
            steps.append(Dock(path, letter, self._target(pm, pl), m))
            return State(s.links | {link}, angles, new), steps
        return None, f"{text(link)} cannot be closed: {why}"

    def _check_motion(
        self, s: State, home: set[str], own: list[Link], q: Angles, link: Link
    ) -> str | None:
        mm = self.mm
        lim = mm.joint_range
        steps = {m: tuple(deg_to_step(math.degrees(v)) for v in q[m]) for m in home}
        if any(abs(step_to_deg(x)) > lim + 1e-9 for v in steps.values() for x in v):
            return "the pose needs more than the joint range"
        anchor = {self.origin: s.poses.back[self.origin]}
        tree = [x for x in own if x != link]
        for f in (*BETWEEN, 1.0):
            mid: Angles = {}
            for m in home:
                a0 = s.angles.get(m, (0.0, 0.0))
                mid[m] = tuple(a + f * (b - a) for a, b in zip(a0, q[m], strict=True))
            if f == 1.0:  # as the servos will have it: whole steps
                mid = {m: tuple(math.radians(step_to_deg(x)) for x in steps[m]) for m in home}
            poses = forward(mm, tree, mid, anchor)
            if collisions(mm, poses, sorted(home), margin=-0.001):
                return "every pose that closes it drives a module through another"
            if lowest_point(mm, poses, home) < FLOOR:
                return "every pose that closes it goes into the floor"
            for a, _, b in poses.loops:  # loops already closed stay closed on the way
                if np.linalg.norm(poses.closure((a, _, b))[2][:3]) > 0.005:
                    return "the motion would pull an existing loop apart"
        a, c, b = link
        here, there = poses.connector(a, c), poses.connector(b, B)
        ok, dist = meets(mm, here, there)
        if not ok or dist > mm.capture_distance / 2:
            return "the servos' whole steps leave the connectors apart"
        return None

    def _moved(self, s: State, home: set[str], q: Mapping[str, Sequence[float]]) -> bool:
        return any(
            max(abs(a - b) for a, b in zip(s.angles.get(m, (0.0, 0.0)), q[m], strict=True))
            > math.radians(0.05)
            for m in home
        )

    def _motion(self, s: State, home: set[str], q: Mapping[str, Sequence[float]]) -> Motion:
        poses, biggest = [], 0.0
        for m in sorted(home, key=lambda m: (len(cast(Path, route(s.links, self.origin, m))), m)):
            old = s.angles.get(m, (0.0, 0.0))
            if max(abs(a - b) for a, b in zip(old, q[m], strict=True)) <= math.radians(0.05):
                continue
            biggest = max(
                biggest, *(abs(math.degrees(a - b)) for a, b in zip(old, q[m], strict=True))
            )
            pitch, yaw = (round(math.degrees(v), 1) + 0.0 for v in q[m])
            poses.append(Pose(cast(Path, route(s.links, self.origin, m)), pitch, yaw, m))
        return Motion(tuple(poses), max(1.0, round(biggest / PLAN_SPEED, 1)))

    def _cycle(self, links: Links, link: Link) -> list[str]:
        """Modules on the loop that `link` would close."""
        a, _, b = link
        path = route(links, a, b) or ()
        out, here = [a], a
        hops: dict[End, str] = {}
        for x, c, y in links:
            hops[(x, NAMES[c])] = y
            hops[(y, "b")] = x
        for letter in path:
            here = hops[(here, letter)]
            out.append(here)
        return out

    def _approach(self, s: State, link: Link) -> Outcome:
        mm = self.mm
        home = piece_of(self.modules, s.links, self.origin)
        a, c, b = link
        actor, ac, partner = (a, c, (b, B)) if a in home else (b, B, (a, c))
        end, why = feasible(mm, s.links, home, actor, ac, partner, s.poses)
        if end is None:
            return None, f"{text(link)} cannot be reached by an approach: {why}"
        steps: list[Step] = []
        straight = {m: (0.0, 0.0) for m in home}
        if self._moved(s, home, straight):
            steps.append(self._motion(s, home, straight))
        (m, letter), path, (pm, pl) = self._actor(s, link)
        if m not in home:  # the actor must be of the moving piece
            m, letter, (pm, pl) = actor, NAMES[ac], (partner[0], NAMES[partner[1]])
            path = cast(Path, route(s.links, self.origin, m))
        steps.append(Approach(path, letter, self._target(pm, pl), m))
        angles = dict(s.angles, **straight)
        new = Poses(mm)
        new.back = dict(s.poses.back, **end.back)
        new.front = dict(s.poses.front, **end.front)
        return State(s.links | {link}, angles, new), steps

    def _small(self, s: State) -> float:
        """Extra cost of an approach by a piece of fewer than four modules: short chains
        crawl poorly (the paper: snakes of more than three modules move properly)."""
        return 2.0 * max(0, 4 - len(piece_of(self.modules, s.links, self.origin)))

    # -- the search --------------------------------------------------------------------
    def stranded(self, links: Links) -> bool:
        home = piece_of(self.modules, links, self.origin)
        return any(a not in home and b not in home for a, _, b in links ^ self.goal)

    def search(self, start: State) -> tuple[State, list[Step]]:
        count = itertools.count()
        h = lambda links: len(links ^ self.goal)
        frontier: list[tuple[float, int, float, State, list[Step]]]
        frontier = [(h(start.links), next(count), 0.0, start, [])]
        best = {start.links: 0.0}
        expanded = 0
        while frontier:
            _, _, cost, s, steps = heapq.heappop(frontier)
            if s.links == self.goal:
                return s, steps
            expanded += 1
            if expanded > MAX_STATES:
                break
            for kind, link in self.moves(s):
                new_links = s.links - {link} if kind == "undock" else s.links | {link}
                g = cost + COST[kind] + (self._small(s) if kind == "approach" else 0.0)
                if best.get(new_links, math.inf) <= g or self.stranded(new_links):
                    continue
                new, more = self.apply(s, kind, link)
                if new is None:
                    self.reasons[link] = cast(str, more)
                    continue
                best[new_links] = g
                more_steps = cast(list[Step], more)
                heapq.heappush(
                    frontier, (g + h(new_links), next(count), g, new, steps + more_steps)
                )
        missing = sorted(self.goal - self.start_links, key=text)
        why = [self.reasons[x] for x in missing if x in self.reasons]
        raise PlanError(
            "no sequence of undocks, joint motions and docks from "
            f"{self.origin} reaches it" + (f" ({'; '.join(why)})" if why else "")
        )


def plan(
    robot: Configuration, goal: Configuration, origin: str, mm: ModuleModel | None = None
) -> tuple[list[Step], State]:
    """Steps (plan.steps) that take `robot` to `goal` (Configurations over the same module
    names), carried out from module `origin`; PlanError says why there are none."""
    if mm is None:
        from ..physics.model import ModuleModel

        mm = ModuleModel()
    if set(goal.modules) != set(robot.modules):
        extra = sorted(set(goal.modules) - set(robot.modules))
        gone = sorted(set(robot.modules) - set(goal.modules))
        what = [f"{', '.join(extra)} not in the robot"] if extra else []
        what += [f"{', '.join(gone)} missing from the goal"] if gone else []
        raise PlanError("the goal is over other modules: " + "; ".join(what))
    if origin not in robot.modules:
        raise PlanError(f"no module {origin!r} in the robot")
    planner = Planner(mm, robot, goal, origin)
    start = start_state(mm, robot, origin)
    final, steps = planner.search(start)
    return steps, final


__all__ = ["PlanError", "plan", "route", "text"]

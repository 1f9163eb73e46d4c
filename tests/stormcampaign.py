"""The fault campaign: seeded random storms and a global oracle that judges their outcome.

A storm is a scenario (a dict of the scenario schema, so that a failing one is saved as a
file and replayed with `conro run`): a random valid robot of up to 200 modules, loops
included; competing `move` and `stop` tasks with priorities, given at random times to
random modules; every topology event (detach, attach, add, remove, fail, hot swaps: one
connector leaving its partner for another at the same instant), loss changes up to 0.3,
and clock drift.  Events come in bursts (seconds apart, or at one instant) and quiet spells
(longer than any recovery).

The oracle is written from the contract (SPEC section 6) with networkx, independently of
the controller: it keeps its own link table, and for every module the set of tasks the
module may hold.  A task given to a module may reach all of its component; after a quiet
spell a component has agreed on the best task its modules held (so the candidates narrow
to the tasks that could be that best); a task given to a settled component that stays
quiet beats every task of its priority or below there (a newer task at equal priority
supersedes).  Where events overlap the oracle accepts every outcome the contract allows,
and says how many components it could judge exactly.

After the storm it checks, on the live robot: each component agrees on exactly one task,
an allowed one; every module runs that task's gait for the component's shape (shapeoracle,
`hold` under stop); no module is left in negotiation; the recovery after the last change
took no longer than its bound, and its messages stayed within theirs (docs/reliability.md).
"""

import math
import random

import networkx as nx

from shapeoracle import classify

MALES = ("l", "r", "f")
QUIET = 20.0  # seconds: longer than any recovery of a storm (bench/storms.py checks it)
FINAL = 40.0  # seconds after the last event before the storm is judged
NO_TASK = None
KINDS = ("detach", "detach", "attach", "attach", "add", "remove", "fail", "swap", "swap2", "loss")


# -- the oracle's own view of the robot ---------------------------------------------------
class Robot:
    """Links and life as the oracle knows them, from the storm's own events."""

    def __init__(self, modules, links):
        self.modules = list(modules)
        self.links = set(links)  # (male, letter, female)
        self.failed = set()

    def live(self):
        return [m for m in self.modules if m not in self.failed]

    def graph(self):
        g = nx.Graph()
        live = set(self.live())
        g.add_nodes_from(live)
        g.add_edges_from((a, b) for a, _, b in self.links if a in live and b in live)
        return g

    def components(self):
        return [sorted(c) for c in nx.connected_components(self.graph())]

    def component_of(self, m):
        return sorted(nx.node_connected_component(self.graph(), m))

    def free_males(self):
        used = {(a, c) for a, c, _ in self.links}
        return [(m, c) for m in self.live() for c in MALES if (m, c) not in used]

    def free_backs(self):
        used = {b for _, _, b in self.links}
        return [m for m in self.live() if m not in used]

    def link_objects(self):  # what shapeoracle.classify reads
        return sorted(self.links)


def link_text(link):
    a, c, b = link
    return f"{a}.{c}-{b}.b"


# -- making a storm -----------------------------------------------------------------------
def random_robot(rng, n, loops):
    """Names and links of a random valid robot: a tree grown by docking each new module's
    back onto a free male connector, then `loops` links closing cycles."""
    names = [f"m{i}" for i in range(1, n + 1)]
    free = []
    links = []
    for i, name in enumerate(names):
        if i:
            k = rng.randrange(len(free))
            free[k], free[-1] = free[-1], free[k]
            a, c = free.pop()
            links.append((a, c, name))
        free += [(name, c) for c in MALES]
    backs = [names[0]]  # only the first module's back is free in a tree
    for _ in range(loops):
        if not backs:
            break
        b = backs.pop()
        options = [(a, c) for a, c in free if a != b]
        a, c = options[rng.randrange(len(options))]
        free.remove((a, c))
        links.append((a, c, b))
    return names, links


def make_storm(seed, max_modules=200):
    """(scenario dict, oracle bookkeeping) of storm number `seed`."""
    rng = random.Random(seed)
    n = int(round(math.exp(rng.uniform(math.log(2), math.log(max_modules)))))
    names, links = random_robot(rng, n, rng.choice((0, 0, 1, 1, 2, 3)) if n > 2 else 0)
    robot = Robot(names, links)
    loss = rng.choice((0.0, 0.0, 0.05, 0.1, 0.2, 0.3))
    drift = rng.choice((0, 50, 100, 200))
    t = rng.uniform(0.0, 2.0)  # the first task, perhaps while probing still finds links
    events = []
    added = 0
    rest = ["task"] * rng.randint(0, 3)  # competing tasks, spread over the storm
    rest += [rng.choice(KINDS) for _ in range(rng.randint(1, 8))]
    rng.shuffle(rest)
    for k, what in enumerate(["task"] + rest):
        if k:
            t += rng.uniform(0.0, 3.0) if rng.random() < 0.5 else rng.uniform(QUIET, QUIET + 5)
            if rng.random() < 0.1:
                t = events[-1]["at"]  # at the very same instant as the one before
        t = round(t, 3)
        ev = _event(rng, robot, what, t, added)
        if ev is None:
            continue
        if "add" in ev:
            added += 1
        events.append(ev)
    scenario = {
        "name": f"storm-{seed}",
        "seed": seed,
        "robot": {"modules": names, "links": [link_text(x) for x in links]},
        "link": {"loss": loss, "drift_ppm": drift},
        "until": round(events[-1]["at"] + FINAL, 3),
        "events": events,
    }
    return scenario


def _event(rng, robot, what, t, added):
    """One event valid on the oracle's robot of its time (applied to it), or None."""
    live = robot.live()
    if what == "task":
        if not live:
            return None
        name = rng.choice(("move", "move", "stop"))
        prio = rng.choice((0, 0, 1, 2))
        return {"at": t, "task": {"module": rng.choice(live), "name": name, "priority": prio}}
    if what == "loss":
        return {"at": t, "loss": rng.choice((0.0, 0.1, 0.2, 0.3))}
    if what == "detach" and robot.links:
        link = sorted(robot.links)[rng.randrange(len(robot.links))]
        robot.links.discard(link)
        return {"at": t, "detach": link_text(link)}
    if what in ("attach", "add"):
        males = robot.free_males()
        if not males:
            return None
        a, c = males[rng.randrange(len(males))]
        if what == "add":
            name = f"x{added + 1}"
            robot.modules.append(name)
            robot.links.add((a, c, name))
            return {"at": t, "add": {"module": name, "links": [link_text((a, c, name))]}}
        backs = [b for b in robot.free_backs() if b != a]
        if not backs:
            return None
        link = (a, c, backs[rng.randrange(len(backs))])
        robot.links.add(link)
        return {"at": t, "attach": link_text(link)}
    if what in ("remove", "fail") and len(live) > 1:
        victim = live[rng.randrange(len(live))]
        if what == "remove":
            robot.modules.remove(victim)
            robot.links = {x for x in robot.links if victim not in (x[0], x[2])}
            return {"at": t, "remove": victim}
        robot.failed.add(victim)
        return {"at": t, "fail": victim}
    if what == "swap":  # a male connector leaves its partner for a free back, at once
        live_set = set(live)
        ours = [x for x in sorted(robot.links) if x[0] in live_set and x[2] in live_set]
        if not ours:
            return None
        a, c, b = ours[rng.randrange(len(ours))]
        backs = [m for m in robot.free_backs() if m not in (a, b)]
        if not backs:
            return None
        new = (a, c, backs[rng.randrange(len(backs))])
        robot.links.discard((a, c, b))
        robot.links.add(new)
        return {"at": t, "swap": [link_text((a, c, b)), link_text(new)]}
    if what == "swap2":  # two links trade their back ends at once: nobody sees a gap
        live_set = set(live)
        ours = [x for x in sorted(robot.links) if x[0] in live_set and x[2] in live_set]
        for _ in range(8):
            if len(ours) < 2:
                return None
            x, y = rng.sample(ours, 2)
            nx_, ny = (x[0], x[1], y[2]), (y[0], y[1], x[2])
            if nx_[0] != nx_[2] and ny[0] != ny[2]:
                robot.links -= {x, y}
                robot.links |= {nx_, ny}
                return {
                    "at": t,
                    "swap": [link_text(x), link_text(y), link_text(nx_), link_text(ny)],
                }
        return None
    return None


def scenario_events(storm):
    """The storm's events in the scenario schema: a swap is detaches and attaches at once."""
    out = []
    for ev in storm["events"]:
        if "swap" not in ev:
            out.append(ev)
            continue
        links = ev["swap"]
        half = len(links) // 2
        out += [{"at": ev["at"], "detach": x} for x in links[:half]]
        out += [{"at": ev["at"], "attach": x} for x in links[half:]]
    return out


def as_scenario(storm):
    return dict(storm, events=scenario_events(storm))


# -- the oracle -----------------------------------------------------------------------------
def _prio(task):
    return -math.inf if task is NO_TASK else task[1]


def _settle(cands, comp):
    """A component that had a quiet spell has agreed on the best task its modules held:
    the candidates are the tasks that can be that best."""
    held = set().union(*(cands[m] for m in comp)) - {NO_TASK}
    floor = max(min(_prio(x) for x in cands[m]) for m in comp)
    result = {x for x in held if x[1] >= floor}
    if all(NO_TASK in cands[m] for m in comp):
        result.add(NO_TASK)  # perhaps no task ever reached any of them
    for m in comp:
        cands[m] = set(result)


def expected(storm):
    """(the oracle's final robot, {component: set of allowed (task name, priority)})."""
    robot = Robot(storm["robot"]["modules"], [_parse(x) for x in storm["robot"]["links"]])
    cands = {m: {NO_TASK} for m in robot.modules}
    events = sorted(storm["events"], key=lambda e: e["at"])  # stable: file order at one time
    for k, ev in enumerate(events):
        t = ev["at"]
        quiet_before = k == 0 or t - events[k - 1]["at"] >= QUIET
        quiet_after = k + 1 == len(events) or events[k + 1]["at"] - t >= QUIET
        _apply(robot, cands, ev)
        if "attach" in ev or "add" in ev or "swap" in ev:
            # Pieces joined: any task held in the new component may flow to any module.
            for comp in robot.components():
                pool = set().union(*(cands[m] for m in comp)) - {NO_TASK}
                for m in comp:
                    cands[m] |= pool
        if "task" in ev:
            name, prio = ev["task"]["name"], ev["task"].get("priority", 0)
            task = (name, prio)
            m = ev["task"]["module"]
            comp = robot.component_of(m)
            # The module given the task holds it, unless it holds a better one: a newer
            # task beats what it holds at its priority or below, if it knew of that tree
            # (its component had settled); one of equal priority that was given about as
            # early, and reaches it later, may still win.
            held = cands[m]
            beats = any(_prio(x) <= prio for x in held)
            mine = {x for x in held if _prio(x) > prio or not quiet_before and _prio(x) == prio}
            mine |= {task} if beats else set()
            if quiet_before and quiet_after:
                # A settled component that stays quiet: all of it follows the module.
                for x in comp:
                    cands[x] = set(mine)
            else:
                for x in comp:
                    cands[x].add(task)
                cands[m] = mine
        if quiet_after:
            for comp in robot.components():
                _settle(cands, comp)
    return robot, {tuple(c): cands[c[0]] for c in robot.components()}


def _parse(text):
    male, female = text.split("-")
    a, c = male.split(".")
    return (a, c, female.split(".")[0])


def _apply(robot, cands, ev):
    if "detach" in ev:
        robot.links.discard(_parse(ev["detach"]))
    elif "attach" in ev:
        robot.links.add(_parse(ev["attach"]))
    elif "swap" in ev:
        links = ev["swap"]
        half = len(links) // 2
        robot.links -= {_parse(x) for x in links[:half]}
        robot.links |= {_parse(x) for x in links[half:]}
    elif "add" in ev:
        name = ev["add"]["module"]
        robot.modules.append(name)
        robot.links |= {_parse(x) for x in ev["add"]["links"]}
        cands[name] = {NO_TASK}
    elif "remove" in ev:
        victim = ev["remove"]
        robot.modules.remove(victim)
        robot.links = {x for x in robot.links if victim not in (x[0], x[2])}
    elif "fail" in ev:
        robot.failed.add(ev["fail"])


# -- bounds (docs/reliability.md) ------------------------------------------------------------
def recovery_bound(params, loss, depth):
    """Seconds from the last change until every module of a component runs its new
    behaviour in step (docs/reliability.md):

        detection   silence limit + one tick + T1, the limit for the misses that loss
                    1.25 x `loss` needs (probing estimates the loss from the pulses it
                    missed, and the estimate of a few links runs above the true rate)
        waves       EXPLORE down, ECHO up, START down and the start lead over `depth`
                    hops: 4·depth + 1 hops, each frame sent 1 / (1 - loss) times on
                    average, a retry costing its acknowledgement deadline and a back-off
        slack       under loss, one pulse spacing and one retry more: the spread of the
                    retries on a short path
    """
    from conro.core.messages import START_SIZE
    from conro.core.wire import MAX_FRAME, OVERHEAD

    p = params
    estimate = min(0.9, 1.25 * loss)
    detect = p.silence_limit(p.misses_needed(estimate)) + p.tick + p.t1
    hop = p.t3 + p.frame_time(START_SIZE + OVERHEAD)
    # A lost frame costs its acknowledgement deadline (T1) and a back-off of T2 + the
    # longest frame + up to T1 more.
    retry = p.t1 + p.t2 + p.frame_time(MAX_FRAME) + p.t1
    q = loss / (1.0 - loss)
    slack = p.tick + retry if loss > 0 else 0.0
    return detect + (4 * depth + 1) * (hop + q * retry) + slack


def message_bound(initiations, modules, links):
    """Negotiation frames (EXPLORE, ECHO, START) of `initiations` trees on a robot of
    `modules` and `links`: each sends EXPLORE at most once per connector end, ECHO and
    START at most once per tree link (docs/protocol.md)."""
    return initiations * (2 * links + 2 * (modules - 1))


# -- running and judging ---------------------------------------------------------------------
def run_storm(storm):
    """Run one storm through the scenario runner and judge it; returns a dict of figures."""
    from conro.core.negotiation import DONE
    from conro.core.params import LinkParams
    from conro.core.registry import K_ECHO, K_EXPLORE, K_START
    from conro.core.tasks import task_name
    from conro.scenario import load_scenario, run_scenario

    scenario = as_scenario(storm)
    loaded = load_scenario(scenario)
    changes = [e["at"] for e in storm["events"] if "loss" not in e]
    last = max(changes)
    # Probing's loss estimate never falls below the link's own loss and forgets slowly:
    # detection is bounded by the highest loss of the run.
    loss = max([storm["link"]["loss"]] + [e["loss"] for e in storm["events"] if "loss" in e])
    mark = {}

    def snapshot(world, t):
        mark["frames"] = sum(world.frames_by_kind.values())

    result = run_scenario(loaded, setup=lambda w: w.schedule(last, "call", snapshot))
    world = result.world
    rules = loaded.rules
    robot, allowed = expected(storm)
    out = {
        "seed": storm["seed"],
        "modules": len(robot.live()),
        "loss": loss,
        "stall": [],
        "wrong": [],
        "exact": 0,
        "judged": 0,
    }
    true_links = _world_links(world)
    if true_links != {x for x in robot.links if x[0] in world.index and x[2] in world.index}:
        out["wrong"].append("the oracle's links differ from the world's")
    depth = 0
    for comp, tasks in allowed.items():
        out["judged"] += 1
        out["exact"] += len(tasks) == 1
        negs = [world.controller(m).neg for m in comp]
        if all(n is None or not n.task for n in negs):
            if NO_TASK not in tasks:
                out["stall"].append(f"{list(comp[:4])}: no task reached it")
            continue
        if tasks == {NO_TASK}:
            out["wrong"].append(f"{list(comp[:4])}: a task from nowhere")
            continue
        if (
            not all(n is not None and n.state == DONE for n in negs)
            or len({n.key for n in negs}) != 1
        ):
            out["stall"].append(f"{list(comp[:4])}... ({len(comp)}): no single finished tree")
            continue
        neg = negs[0]
        got = (task_name(neg.task), neg.key[0])
        if got not in tasks:
            out["wrong"].append(f"{list(comp[:4])}: agreed {got}, allowed {sorted(tasks, key=str)}")
            continue
        gait = classify(robot, list(comp)) if got[0] == "move" else "hold"
        if rules.gaits[neg.gait] != gait or {n.total for n in negs} != {len(comp)}:
            out["wrong"].append(f"{list(comp[:4])}: gait {rules.gaits[neg.gait]} not {gait}")
        depth = max(depth, nx.diameter(robot.graph().subgraph(comp)))
    # Recovery: until the last live module started its behaviour in step.
    live = [world.index[m] for m in robot.live()]
    starts = [t for t, _ in map(world.obs.started, live) if t is not None]
    out["recovery"] = max(0.0, max(starts, default=last) - last)
    out["depth"] = depth
    out["bound"] = recovery_bound(LinkParams(), loss, depth)
    n = max(1, len(robot.live()))
    out["messages_per_module"] = (sum(world.frames_by_kind.values()) - mark["frames"]) / n
    # Negotiation frames of the whole storm against the bound of its initiations.
    kinds = (K_EXPLORE, K_ECHO, K_START)
    negotiation = sum(world.frames_by_kind.get(k, 0) - world.obs.retried.get(k, 0) for k in kinds)
    most_links = max(len(storm["robot"]["links"]), len(robot.links)) + sum(
        1 for e in storm["events"] if "attach" in e or "add" in e
    )
    bound = message_bound(world.obs.counts.get("initiate", 0), len(world.names), most_links)
    out["negotiation_messages"] = negotiation
    out["message_bound"] = bound
    if negotiation > bound:
        out["wrong"].append(f"{negotiation} negotiation messages, bound {bound}")
    out["ok"] = not out["stall"] and not out["wrong"]
    return out


def _world_links(world):
    links = set()
    for i, name in enumerate(world.names):
        if not world.present[i]:
            continue
        for c in (1, 2, 3):
            q = world.peer[i * 4 + c]
            if q >= 0:
                links.add((name, "blrf"[c], world.names[q >> 2]))
    return links

"""DISTINCT and D-BEST: which tree a module belongs to, when the tree is done, and what
the module does then.

Every module that is given a task (or, under FEATURE, notices a change of its connectors
while it holds one) starts a tree of its own: it draws a key

    key = (priority, generation, epoch, ticket)       compared in that order

where generation is one more than the newest the module has heard of when the task was
given from outside (so that a newer task beats an older one of the same priority, even one
that a re-negotiation carries), epoch is one more than the largest epoch it has heard of
(so that a newer negotiation of the same task beats an older one) and ticket is a 32-bit
number from the module's own generator (so that two simultaneous initiators differ without
identifiers).  It sends EXPLORE(key) on every active connector.

A module that hears EXPLORE of a better key than its own joins that tree: the connector it
heard it on becomes its parent, and it sends EXPLORE on all its other active connectors.
Worse keys are refused: the refuser answers with its own, better EXPLORE if it has not
sent one on that connector, so the loser learns of the winner (echo with extinction).
EXPLORE of its own key from a neighbour counts as that neighbour's answer (a link that
closes a cycle).  A module that has an answer from every connector but its parent reports
ECHO to the parent, with what its subtree looks like (shape.py); the parent adds the
child's report to its own.  The module without a parent that has every answer is the root
of the one tree left: negotiation has terminated, every module of the component holds its
task.  The root decides the gait from the counts and sends START down the tree: each child
learns the gait, its own role and axial offset (computed by its parent from the link
between them), and the shared time reference; it selects its behaviour from the decision
rules and runs it in step (behaviour.py).  Every sync_period the root re-sends the time
reference down the tree (SYNC), which bounds the phase error that clock drift causes.

One initiator on a tree of N modules: N-1 EXPLORE, N-1 ECHO, N-1 START, in 3·D hops;
behaviour selection adds no message; re-synchronisation costs N-1 messages per period.
The argument for these bounds and for k initiators is in docs/protocol.md.
"""

from .actions import NOTE, TIMER
from .messages import (
    F_HALF,
    F_SPINE,
    START_SIZE,
    encode_echo,
    encode_explore,
    encode_start,
    encode_sync,
)
from .ports import MASK_COUNT, B, F
from .registry import K_ECHO, K_EXPLORE, K_START, K_SYNC, SLOT_SYNC, next_token, timer_key
from .shape import (
    G_BUTTERFLY,
    G_HOLD,
    ROLE_NONE,
    ROLE_SPINE,
    axial_step,
    is_spine,
    own_counts,
    role_from_child,
    role_from_parent,
    verdict,
)
from .tasks import MOVE, PRIORITY_MIN

# -- states -----------------------------------------------------------------------------------
IDLE = 0  # no task yet (the initial state; a module never returns to it)
ACTIVE = 1  # in a tree, waiting for answers from its connectors
ECHOED = 2  # reported to the parent, waiting for START
DONE = 3  # START received (or sent, by the root): the component agreed
STATE_NAMES = ("IDLE", "ACTIVE", "ECHOED", "DONE")

# -- events -----------------------------------------------------------------------------------
GIVE = 0  # a task from outside
CHANGE = 1  # FEATURE: a connector appeared, vanished or changed partner; a frame was lost
EXPLORE = 2  # an EXPLORE(key) on connector c
ECHO = 3  # an ECHO(key, counts) on c
START = 4  # a START(key, ...) on c
SYNC = 5  # a SYNC(key, age) on c
SYNC_DUE = 6  # the root's SYNC timer
SETTLED = 7  # probing settled: answer what was heard meanwhile
EVENT_NAMES = ("task", "change", "explore", "echo", "start", "sync", "sync timer", "settled")

ANY = (IDLE, ACTIVE, ECHOED, DONE)
IN_TREE = (ACTIVE, ECHOED, DONE)
STARTED = (ACTIVE, DONE)  # where a tree of our own leaves us (DONE when we are alone)

# Every transition, written once.  The handlers below are written out for speed; the test
# tests/test_negotiation_table.py drives every row and checks that the code does what the
# row says, and docs/protocol.md's diagram is drawn from it.  Rows of one (state, event)
# are tried in order; the first whose guard holds is taken (GUARDS says them in words).
# fmt: off
TRANSITIONS = (
    # states            event     guard            action         next (None: unchanged)
    (IN_TREE,          GIVE,     "outranked",     "outranked",   None),
    (ANY,              GIVE,     "",              "initiate",    STARTED),
    (IN_TREE,          CHANGE,   "",              "initiate",    STARTED),
    ((IDLE,),          CHANGE,   "",              "nothing",     None),
    ((IDLE,),          EXPLORE,  "unsettled",     "keep",        None),
    (ANY,              EXPLORE,  "better",        "join",        (ACTIVE, ECHOED)),
    (IN_TREE,          EXPLORE,  "worse_known",   "initiate",    STARTED),
    ((ACTIVE,),        EXPLORE,  "ours_waited",   "answered",    IN_TREE),
    ((ACTIVE,),        EXPLORE,  "worse_new",     "refuse_wait", (ACTIVE,)),
    ((ECHOED, DONE),   EXPLORE,  "worse_new",     "refuse",      None),
    (IN_TREE,          EXPLORE,  "",              "note",        None),
    ((ACTIVE,),        ECHO,     "ours_waited",   "child",       IN_TREE),
    (IN_TREE,          ECHO,     "ours_late",     "late_child",  None),
    (ANY,              ECHO,     "",              "nothing",     None),
    ((ECHOED,),        START,    "ours_parent",   "done",        (DONE,)),
    (ANY,              START,    "",              "nothing",     None),
    ((DONE,),          SYNC,     "ours_parent",   "resync",      None),
    (ANY,              SYNC,     "",              "nothing",     None),
    ((DONE,),          SYNC_DUE, "root_current",  "send_sync",   None),
    (ANY,              SYNC_DUE, "",              "nothing",     None),
    ((IDLE,),          SETTLED,  "",              "replay",      ANY),
)
# fmt: on
GUARDS = {
    "": "otherwise",
    "outranked": "our tree's priority is higher",
    "unsettled": "probing has not settled yet",
    "better": "a better key than ours (or we have none)",
    "worse_known": "a worse key from our parent, or from a neighbour that had answered us",
    "ours_waited": "our key, from a connector we wait on",
    "worse_new": "a worse key, from a connector that has not had ours",
    "ours_late": "our key, from a neighbour that is not yet our child (it joined late)",
    "ours_parent": "our key, from our parent",
    "root_current": "we are the root and the timer is the current one",
}
WHY = {
    "outranked": "noted and dropped",
    "initiate": "a tree of our own: EXPLORE on every active connector",
    "nothing": "",
    "keep": "kept, the best per connector, until probing has settled",
    "join": "the connector becomes our parent; EXPLORE on every other",
    "answered": "a link that closes a cycle: both ends explored it",
    "refuse_wait": "answer with our EXPLORE and wait: its module will join us and report",
    "refuse": "answer with our EXPLORE",
    "note": "note what the neighbour is",
    "child": "add the subtree's counts; the last answer reports (or terminates)",
    "late_child": "a child that joined after we reported: START to it now, or at the end",
    "done": "take the gait, role and time reference; START to every child",
    "resync": "take the new time reference; SYNC to every child",
    "send_sync": "SYNC to every child, re-arm",
    "replay": "answer every EXPLORE heard, the best first",
}

_NO_ROLE = (ROLE_NONE, 0, 0, 0)

# What we know of each neighbour (Negotiation.remote[c]): its connector on the link (bits
# 0-1) and whether it is a spine module (bit 2), from the `info` byte of its messages.
_CONNECTOR = 3
_SPINE = 4
_KNOWN = 8  # we have heard from it in this tree or an earlier one

# The subtree's counts while we wait for it (Negotiation.acc), as ECHO carries them.
_MODULES, _ENDS, _HEIGHT, _LATERAL, _SPINES, _PIECES = 0, 1, 2, 3, 4, 5


def _spine_f(remote):
    """Whether what we know of a neighbour says: a spine module, on its f connector."""
    return remote & _KNOWN and remote & _CONNECTOR == F and remote & _SPINE


class Negotiation:
    __slots__ = (
        "ctl",
        "task",
        "key",
        "max_epoch",
        "max_gen",
        "parent",
        "waiting",
        "sent",
        "children",
        "mask",
        "remote",
        "acc",
        "flags",
        "found",
        "state",
        "root",
        "total",
        "depth",
        "gait",
        "role",
        "axial",
        "lead",
        "ref",
        "sync_token",
        "heard",
    )

    def __init__(self, ctl):
        # The owning controller: its topology, settled, rng, rules, p (parameters),
        # send_message, hop_time and behaviour_start / _stop / _resync.
        self.ctl = ctl
        self.task = 0
        self.key = None
        self.max_epoch = 0
        self.max_gen = 0  # the newest task generation heard of
        self.parent = -1
        self.waiting = 0  # connectors whose answer is still missing
        self.sent = 0  # connectors that have our EXPLORE of the current key
        self.children = 0  # connectors whose modules reported to us: our subtrees
        self.mask = 0  # our active connectors when we joined (our type)
        self.remote = bytearray(4)  # per connector: what we know of the neighbour (_KNOWN)
        # the counts over our subtree while we wait for it (_MODULES ... _PIECES; shape.py)
        self.acc = None
        self.flags = 0
        self.found = None  # our role seen from a subtree that holds the spine, if any
        self.state = IDLE
        self.root = False
        self.total = 0
        self.depth = 0
        self.gait = 0
        self.role = _NO_ROLE
        self.axial = 0
        self.lead = 0.0
        self.ref = 0.0  # local time of the root's reference moment
        self.sync_token = 0
        # Before probing has settled: per connector the best EXPLORE heard, (task, key,
        # info) or None, answered once it has (replay_heard).
        self.heard = None

    def remotes(self):
        """remote as a list: what we know of the neighbour on each connector (_KNOWN,
        _CONNECTOR, _SPINE bits; a C array in the compiled build)."""
        return [self.remote[c] for c in range(4)]

    # -- starting a tree ---------------------------------------------------------------
    def give(self, now, task, priority, out):
        """A task given from outside.  Outranked by the tree we are in: noted, dropped.
        Returns whether the task was taken up."""
        if self.key is not None and priority < self.key[0]:
            out.append((NOTE, "outranked", (task, priority)))
            return False
        # A task given now supersedes every task given before it at its priority, even one
        # that a re-negotiation elsewhere carries with a newer epoch: a new generation.
        self.max_gen += 1
        self.initiate(now, task, priority, out, self.max_gen)
        return True

    def initiate(self, now, task, priority, out, gen=None):
        """A tree of our own; gen None: the generation of the task we hold (FEATURE)."""
        self.max_epoch += 1
        if gen is None:
            gen = self.key[1] if self.key is not None else 0
        key = (priority, gen, self.max_epoch, self.ctl.rng.next32())
        out.append((NOTE, "initiate", (task, priority)))
        self._join(now, task, key, -1, out)

    def _info(self, c):
        """The connector info a message carries: our connector c, and whether we are on the
        spine."""
        return c | (4 if is_spine(self.mask) else 0)

    def _join(self, now, task, key, parent, out):
        """Enter the tree of `key` with `parent` (-1: our own): EXPLORE on every other
        active connector and wait for their answers (ACTIVE)."""
        if self.state == DONE:
            self.ctl.behaviour_stop()
            self.sync_token = next_token(self.sync_token)  # a root no longer
        self.task = task
        self.key = key
        self.parent = parent
        self.root = False
        topo = self.ctl.topology
        mine = topo
        if parent >= 0:
            topo |= 1 << parent  # the parent is there: it just spoke to us
            mine &= ~(1 << parent)
        self.mask = topo
        self.waiting = mine
        self.sent = mine
        self.children = 0
        self.acc = [0, 0, 0, 0, 0, 0]
        self.flags = 0
        self.found = None
        self.state = ACTIVE
        if mine:
            ctl = self.ctl
            for c in range(4):
                if mine >> c & 1:
                    msg = encode_explore(task, key, self._info(c))
                    ctl.send_message(now, c, K_EXPLORE, msg, out)
        self._check(now, out)

    # -- messages ----------------------------------------------------------------------
    def on_explore(self, now, c, task, key, info, out):
        """EXPLORE(task, key) from the neighbour on c, whose `info` says its connector and
        spine bit.  May join the better tree, negotiate again (a worse tree where a settled
        neighbour was), take it as an answer, or refuse it with our own (TRANSITIONS)."""
        if key[2] > self.max_epoch:
            self.max_epoch = key[2]
        if key[1] > self.max_gen:
            self.max_gen = key[1]
        if not self.ctl.settled:
            self._hear(c, task, key, info)
            return
        mine = self.key
        if mine is None or key > mine:
            self.remote[c] = info | _KNOWN
            self._join(now, task, key, c, out)
            return
        bit = 1 << c
        if key < mine and (c == self.parent or self.sent & bit and not self.waiting & bit):
            # A worse tree from a connector whose module had settled with us (our parent,
            # or one that has answered ours): whoever is there now is another module, put
            # in its place so fast that probing saw no gap.  Negotiate again, as after a
            # change of topology.
            self.remote[c] = info | _KNOWN
            self.initiate(now, self.task, mine[0], out)
            return
        if key == mine:
            self.remote[c] = info | _KNOWN
        if key == mine and self.waiting & bit:
            self.waiting &= ~bit  # a link that closes a cycle: both ends explored it
            self._check(now, out)
        elif not self.sent & bit and c != self.parent:
            # The sender has not heard our key (a worse tree, or it found us late):
            # answer with it.  A worse tree's module will join ours and report to us.
            self.sent |= bit
            if key < mine and self.state == ACTIVE:
                self.waiting |= bit
            msg = encode_explore(self.task, mine, self._info(c))
            self.ctl.send_message(now, c, K_EXPLORE, msg, out)

    # -- before probing has settled ---------------------------------------------------
    def _hear(self, c, task, key, info):
        """Keep the best tree heard on c before probing settled (answered once it has)."""
        heard = self.heard
        if heard is None:
            heard = self.heard = [None, None, None, None]
        if heard[c] is None or key > heard[c][1]:
            heard[c] = (task, key, info)

    def heard_priority(self):
        """The highest priority of the trees heard of before settling (or below any)."""
        best = PRIORITY_MIN - 1
        if self.heard is not None:
            for h in self.heard:
                if h is not None and h[1][0] > best:
                    best = h[1][0]
        return best

    def replay_heard(self, now, out):
        """Probing has settled: answer what was heard meanwhile, the best tree first (we
        join it; the others are then answers or refusals, as if they came now)."""
        heard = self.heard
        if heard is None:
            return
        self.heard = None
        order = [(heard[c][1], c) for c in range(4) if heard[c] is not None]
        order.sort(reverse=True)
        for key, c in order:
            task, key, info = heard[c]
            self.on_explore(now, c, task, key, info, out)

    def on_echo(self, now, c, key, info, counts, flags, role, out):
        """ECHO from the neighbour on c: the counts of its subtree, and (F_SPINE) our role
        seen from the spine it holds.  A child's last answer makes us report or terminate."""
        if key != self.key:
            return  # the report of a tree we have left
        bit = 1 << c
        self.remote[c] = info | _KNOWN
        if self.waiting & bit:
            self.waiting &= ~bit
            self.children |= bit
            acc = self.acc
            acc[_MODULES] += counts[_MODULES]
            acc[_ENDS] += counts[_ENDS]
            if counts[_HEIGHT] + 1 > acc[_HEIGHT]:
                acc[_HEIGHT] = counts[_HEIGHT] + 1
            acc[_LATERAL] += counts[_LATERAL]
            acc[_SPINES] += counts[_SPINES]
            acc[_PIECES] += counts[_PIECES]
            self.flags |= flags & F_HALF
            if flags & F_SPINE:
                self.found = role_from_child(role, info & _CONNECTOR)
            self._check(now, out)
        elif not self.children & bit:
            # A module that joined after we reported: it hears the end from us.
            self.children |= bit
            if self.state == DONE:
                self._send_start(now, c, out)

    def on_start(self, now, c, task, key, info, total, depth, gait, role, axial, lead, age, out):
        """START from our parent: the negotiation is over; take the component's size, our
        depth, the gait, our role and axial offset, the lead and the time reference (its
        `age` when the frame arrived), and pass it on (DONE)."""
        if key != self.key or c != self.parent or self.state == DONE:
            return
        self.remote[c] = info | _KNOWN
        self.total = total
        self.depth = depth
        self.gait = gait
        self.role = role
        self.axial = axial
        self.lead = lead
        self.ref = now - age
        self._done(now, out)

    def on_sync(self, now, c, key, age, out):
        """SYNC from our parent: the time reference again (drift); pass it on."""
        if key != self.key or c != self.parent or self.state != DONE:
            return
        self.ref = now - age
        self.ctl.behaviour_resync(now, self.ref + self.lead, out)
        self._send_sync(now, out)

    # -- completion ----------------------------------------------------------------------
    def _check(self, now, out):
        """When every neighbour has answered (ACTIVE, nothing waiting): report the subtree
        to the parent (ECHOED), or, without a parent, terminate: the gait verdict, the lead,
        START down the tree (DONE) and the first SYNC."""
        if self.state != ACTIVE or self.waiting:
            return
        # Every neighbour has spoken: add our own share to the subtree's counts.
        acc = self.acc
        mask = self.mask
        spine_behind = mask >> B & 1 and _spine_f(self.remote[B])  # a spine module's f
        lat, half, spine, piece = own_counts(mask, spine_behind)
        acc[_MODULES] += 1
        acc[_ENDS] += MASK_COUNT[mask]
        acc[_LATERAL] += lat
        acc[_SPINES] += spine
        acc[_PIECES] += piece
        if half:
            self.flags |= F_HALF
        if spine:
            self.found = (ROLE_SPINE, 0, 0, 0)
        self.acc = None  # reported: the counts are no longer needed
        if self.parent >= 0:
            self.state = ECHOED
            flags = self.flags | (F_SPINE if self.found is not None else 0)
            role = self.found if self.found is not None else _NO_ROLE
            p = self.parent
            msg = encode_echo(self.key, self._info(p), acc, flags, role)
            self.ctl.send_message(now, p, K_ECHO, msg, out)
            return
        # No parent and every answer in: this tree spans the component.
        self.root = True
        n, ends, height, lateral, spines, pieces = acc
        edges = ends // 2
        built_in = verdict(n, edges, lateral, 1 if self.flags & F_HALF else 0, spines, pieces)
        rules = self.ctl.rules
        # The gait the modules run: the shape's under move; under stop (and while a plan
        # is carried out) every module holds still.
        if self.task == MOVE:
            self.gait = rules.gait_for(built_in, n, edges, lateral, spines)
        else:
            self.gait = G_HOLD
        self.total = n
        self.depth = 0
        # Roles mean something in a spine with legs (and in a user's gait, which may use them)
        legged = self.gait >= G_BUTTERFLY
        self.role = self.found if (self.found is not None and legged) else _NO_ROLE
        self.axial = 0
        # Start together once START has had time to reach the deepest module.
        wave = (height + 1) * self.ctl.hop_time(START_SIZE)
        max_lead = self.ctl.p.max_lead
        self.lead = wave if wave < max_lead else max_lead
        self.ref = now
        out.append((NOTE, "terminated", (self.task, self.key[0], n, edges, self.gait)))
        self._done(now, out)
        # The first SYNC waits for START to be through: before, it would chase it.
        period = self.ctl.p.sync_period
        self._arm_sync(now, out, 1.5 * wave if 1.5 * wave > period else period)

    def _done(self, now, out):
        """The tree agreed: DONE, START to every child, and run our behaviour."""
        self.state = DONE
        ch = self.children
        for c in range(4):
            if ch >> c & 1:
                self._send_start(now, c, out)
        out.append((NOTE, "agreed", (self.task, self.key[0], self.total, self.depth, self.gait)))
        self.ctl.behaviour_start(now, self, out)

    def _send_start(self, now, c, out):
        """START to child c: the totals, the gait, the child's role and the time reference."""
        role = self.role  # the child's role follows from ours along a spine with legs
        if self.gait >= G_BUTTERFLY:
            role = role_from_parent(role, c, 1 if self.remote[c] & _SPINE else 0)
        msg = encode_start(
            self.task,
            self.key,
            self._info(c),
            self.total,
            self.depth + 1,
            self.gait,
            role,
            self.axial + axial_step(c),
            self.lead,
        )
        self.ctl.send_message(now, c, K_START, msg, out)

    def stamp_age(self, now, transit):
        """Age of the time reference when a frame leaving now arrives after `transit`."""
        return now - self.ref + transit

    # -- re-synchronisation ------------------------------------------------------------
    def _arm_sync(self, now, out, delay=None):
        """Arm the root's SYNC timer (one sync_period from now, or after `delay`)."""
        self.sync_token = t = next_token(self.sync_token)
        period = self.ctl.p.sync_period
        out.append((TIMER, timer_key(t, SLOT_SYNC), period if delay is None else delay))

    def on_sync_timer(self, now, token, out):
        """The root's SYNC timer: the time reference down the tree, every sync_period."""
        if token != self.sync_token or not self.root or self.state != DONE:
            return
        self._send_sync(now, out)
        self._arm_sync(now, out)

    def _send_sync(self, now, out):
        """SYNC to every child: the time reference, refreshed down the tree."""
        ch = self.children
        if ch:
            msg = encode_sync(self.key)
            for c in range(4):
                if ch >> c & 1:
                    self.ctl.send_message(now, c, K_SYNC, msg, out)

    # -- FEATURE -------------------------------------------------------------------------
    def topology_changed(self, now, out):
        """A connector appeared, vanished or changed partner, or a negotiation frame was
        lost (CHANGE): negotiate again with the task we hold."""
        if self.task:
            self.initiate(now, self.task, self.key[0], out)

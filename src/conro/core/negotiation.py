"""DISTINCT: how a module decides which tree it belongs to, and when the tree is done.

Every module that is given a task (or, under FEATURE, notices a change of its connectors
while it holds one) starts a tree of its own: it draws a key

    key = (priority, epoch, ticket)       compared in that order

where epoch is one more than the largest epoch the module has heard of (so that a newer
negotiation beats an older one of the same priority) and ticket is a 32-bit number from the
module's own generator (so that two simultaneous initiators of one priority differ without
identifiers).  It sends EXPLORE(key) on every active connector.

A module that hears EXPLORE of a better key than its own joins that tree: the connector it
heard it on becomes its parent, and it sends EXPLORE on all its other active connectors.
Worse keys are refused: the refuser answers with its own, better EXPLORE if it has not
sent one on that connector, so the loser learns of the winner (echo with extinction).
EXPLORE of its own key from a neighbour counts as that neighbour's answer (a link that
closes a cycle).  A module that has an answer from every connector but its parent reports
ECHO(count, ends, height of its subtree) to the parent; the parent adds the child's report
to its own.  The module without a parent that has every answer is the root of the one tree
left: negotiation has terminated, every module of the component holds its task.  It sends
START down the tree, carrying what the reports gathered (module count, links, height) and
each module's depth; a module that receives START has agreed and knows it.

One initiator on a tree of N modules: N-1 EXPLORE, N-1 ECHO, N-1 START, in 3·D hops.
The argument for these bounds and for k initiators is in docs/protocol.md.
"""

from .actions import NOTE
from .messages import (
    K_ECHO,
    K_EXPLORE,
    K_START,
    encode_echo,
    encode_explore,
    encode_start,
)

IDLE = 0  # no task yet
ACTIVE = 1  # in a tree, waiting for answers from its connectors
ECHOED = 2  # reported to the parent, waiting for START
DONE = 3  # START received (or sent, by the root): the component agreed

STATE_NAMES = ("idle", "active", "echoed", "done")

_BITS = (0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4)  # popcount of a connector mask


class Negotiation:
    __slots__ = (
        "ctl",
        "task",
        "key",
        "max_epoch",
        "parent",
        "waiting",
        "sent",
        "children",
        "count",
        "ends",
        "height",
        "state",
        "root",
        "total",
        "edges",
        "tree_height",
        "depth",
    )

    def __init__(self, ctl):
        self.ctl = ctl  # for the active connectors, the generator and sending
        self.task = 0
        self.key = None
        self.max_epoch = 0
        self.parent = -1
        self.waiting = 0  # connectors whose answer is still missing
        self.sent = 0  # connectors that have our EXPLORE of the current key
        self.children = 0  # connectors whose modules reported to us: our subtrees
        self.count = 0
        self.ends = 0
        self.height = 0
        self.state = IDLE
        self.root = False
        self.total = 0
        self.edges = 0
        self.tree_height = 0
        self.depth = 0

    # -- starting a tree ---------------------------------------------------------------
    def give(self, now, task, priority, out):
        """A task given from outside.  Outranked by the tree we are in: noted, dropped."""
        if self.key is not None and priority < self.key[0]:
            out.append((NOTE, "outranked", (task, priority)))
            return
        self.initiate(now, task, priority, out)

    def initiate(self, now, task, priority, out):
        self.max_epoch += 1
        key = (priority, self.max_epoch, self.ctl.rng.next32())
        self._join(now, task, key, -1, out)

    def _join(self, now, task, key, parent, out):
        self.task = task
        self.key = key
        self.parent = parent
        self.root = False
        topo = self.ctl.prober.topo
        mine = topo
        if parent >= 0:
            topo |= 1 << parent  # the parent is there: it just spoke to us
            mine &= ~(1 << parent)
        self.waiting = mine
        self.sent = mine
        self.children = 0
        self.count = 1
        self.ends = _BITS[topo]
        self.height = 0
        self.state = ACTIVE
        if mine:
            payload = encode_explore(task, key)
            send = self.ctl.send_message
            for c in range(4):
                if mine >> c & 1:
                    send(now, c, K_EXPLORE, payload, out)
        self._check(now, out)

    # -- messages ----------------------------------------------------------------------
    def on_explore(self, now, c, task, key, out):
        if key[1] > self.max_epoch:
            self.max_epoch = key[1]
        mine = self.key
        if mine is None or key > mine:
            self._join(now, task, key, c, out)
            return
        bit = 1 << c
        if key == mine and self.waiting & bit:
            self.waiting &= ~bit  # a link that closes a cycle: both ends explored it
            self._check(now, out)
        elif not self.sent & bit and c != self.parent:
            # The sender has not heard our key (a worse tree, or it found us late):
            # answer with it.  A worse tree's module will join ours and report to us.
            self.sent |= bit
            if key < mine and self.state == ACTIVE:
                self.waiting |= bit
            self.ctl.send_message(now, c, K_EXPLORE, encode_explore(self.task, mine), out)

    def on_echo(self, now, c, key, count, ends, height, out):
        if key != self.key:
            return  # the report of a tree we have left
        bit = 1 << c
        if self.waiting & bit:
            self.waiting &= ~bit
            self.children |= bit
            self.count += count
            self.ends += ends
            if height + 1 > self.height:
                self.height = height + 1
            self._check(now, out)
        elif not self.children & bit:
            # A module that joined after we reported: it hears the end from us.
            self.children |= bit
            if self.state == DONE:
                self._send_start(now, c, out)

    def on_start(self, now, c, task, key, total, edges, height, depth, out):
        if key != self.key or c != self.parent or self.state == DONE:
            return
        self.total = total
        self.edges = edges
        self.tree_height = height
        self.depth = depth
        self._done(now, out)

    # -- completion ----------------------------------------------------------------------
    def _check(self, now, out):
        if self.state != ACTIVE or self.waiting:
            return
        if self.parent >= 0:
            self.state = ECHOED
            msg = encode_echo(self.key, self.count, self.ends, self.height)
            self.ctl.send_message(now, self.parent, K_ECHO, msg, out)
            return
        # No parent and every answer in: this tree spans the component.
        self.root = True
        self.total = self.count
        self.edges = self.ends // 2
        self.tree_height = self.height
        self.depth = 0
        out.append((NOTE, "terminated", (self.task, self.key[0], self.total, self.edges)))
        self._done(now, out)

    def _done(self, now, out):
        self.state = DONE
        ch = self.children
        for c in range(4):
            if ch >> c & 1:
                self._send_start(now, c, out)
        out.append((NOTE, "agreed", (self.task, self.key[0], self.total, self.depth)))

    def _send_start(self, now, c, out):
        msg = encode_start(
            self.task, self.key, self.total, self.edges, self.tree_height, self.depth + 1
        )
        self.ctl.send_message(now, c, K_START, msg, out)

    # -- FEATURE -------------------------------------------------------------------------
    def topology_changed(self, now, out):
        """A connector appeared or vanished: negotiate again with the task we hold."""
        if self.task:
            self.initiate(now, self.task, self.key[0], out)

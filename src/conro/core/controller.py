"""THE module controller: one class, identical on every module, sans-IO.

The host hands it events by calling one method per event kind, each with the module's
local clock reading `now` (seconds), and carries out the actions it returns (actions.py).
The controller knows its four connectors and nothing else: no name, no index, no global
address, no module count.

    start(now)                   power-up: begin probing (the first tick)
    on_tick(now)                 the probing tick's timer fired (its key: registry.TICK_KEY)
    on_timer(now, key)           any other timer it asked for fired
    on_line(now, c, level)       the neighbour's handshake line on connector c changed
    on_frame(now, c, data)       a frame (bytes) arrived on c
    on_probe(now, c, sig)        a probing pulse arrived on c (the filter told it from data),
                                 carrying the sender's link signature
    on_task(now, task)           a task was given to this module from outside
    on_dock(now, c, ok)          a DOCK or UNDOCK on c was carried out (ok) or failed
    on_sense(now, c, reading)    what c's docking receiver sensed after our SENSE: None
                                 (nothing) or (strength 0..255, horizontal, vertical)
    send(now, c, payload)        application data to the neighbour on c (hosts, tests)

Every method returns a sequence of actions (possibly a shared tuple: never mutate it).  The
layers inside are one state machine each, in a file of its own: link.py (the handshake),
probing.py (is a neighbour there), negotiation.py (DISTINCT), behaviour.py (running a
behaviour in step), plan.py (reconfiguration).  The controller routes events between them.

Every module holds the same decision rules (a rules.RuleTable, like firmware); without one
it only knows how to hold still.
"""

from .actions import JOINT, NOTE
from .behaviour import Runner
from .joints import PITCH, STEP_STRAIGHT, YAW, clamp_step
from .link import Link
from .messages import (
    decode_echo,
    decode_explore,
    decode_start,
    decode_sync,
    stamp,
)
from .negotiation import Negotiation
from .plan import Plan, decode_done, decode_move, decode_plan, stamp_wait
from .probing import Prober, topology_note
from .registry import (
    K_APP,
    K_ECHO,
    K_EXPLORE,
    K_MOVE,
    K_PING,
    K_PLAN,
    K_PLAN_DONE,
    K_START,
    K_SYNC,
    SLOT_BEHAVIOUR,
    SLOT_MOTION,
    SLOT_PLAN,
    SLOT_PROBE,
    SLOT_SYNC,
    STAMPED_KINDS,
    TICK_KEY,
    key_slot,
    key_token,
)
from .rng import Rng
from .rules import hold_table
from .shape import GAIT_NAMES
from .tasks import RECONFIGURE
from .wire import OVERHEAD

_HOLD = hold_table(GAIT_NAMES)


class Controller:
    __slots__ = (
        "p",
        "rng",
        "link",
        "prober",
        "pitch",
        "yaw",
        "sent",
        "received",
        "bad_frames",
        "neg",
        "rules",
        "runner",
        "plan",
        "pending",
        "posed",
        "_out",
    )

    def __init__(self, seed, params, rules=None):
        self.p = params
        self.rules = rules if rules is not None else _HOLD
        self.rng = Rng(seed)
        self.link = None  # the handshake machines, made on the first communication
        self.prober = Prober(params, 1 + self.rng.next32() % 16383)
        # Internal state of the paper's module: joints and message counts.
        self.pitch = STEP_STRAIGHT
        self.yaw = STEP_STRAIGHT
        self.sent = 0
        self.received = 0
        self.bad_frames = 0
        self.neg = None  # DISTINCT state, made when the module first hears of a task
        self.runner = None  # the behaviour being run, made when the first one starts
        self.plan = None  # reconfiguration plans: made when one passes through this module
        self.pending = None  # a task given before probing settled, taken up when it has
        # A plan's motion put the joints where they are: under reconfigure they stay there
        # (the safe pose would undo the plan's work at every re-negotiation of the plan).
        self.posed = False
        # The actions of the event being handled, for the callbacks; let go of when the
        # event returns them (a module's last list of actions would stay alive till its
        # next event: some 200 bytes a module).
        self._out = None

    # -- what the module knows of itself -------------------------------------------------
    @property
    def topology(self):
        """Bit mask of the connectors this module believes active."""
        return self.prober.topo

    @property
    def settled(self):
        """Whether probing has had time to find every neighbour (negotiation waits)."""
        return self.prober.settled

    @property
    def task(self):
        """(task code, priority) this module holds, or None."""
        neg = self.neg
        return None if neg is None or not neg.task else (neg.task, neg.key[0])

    # -- events from the host --------------------------------------------------------------
    def start(self, now):
        """Power-up: the first probing tick (it pulses every connector)."""
        return self.on_tick(now)

    def on_tick(self, now):
        """The probing tick: CheckTopology and GenerateProbe (probing.py).  When nothing
        changed it returns the prober's cached (PROBE, TIMER) pair; otherwise a list."""
        pr = self.prober
        link = self.link
        seen, acts = pr.tick(now, 0 if link is None else link.busy_mask())
        if seen == pr.topo and not pr.alert:
            return acts
        return self._tick_changed(now, seen, acts)

    def on_probe(self, now, c, sig):
        """A probing pulse with the sender's link signature arrived on c: evidence, which
        the prober records (what it learns waits for the next tick)."""
        return self.prober.pulse(now, c, sig)

    def on_timer(self, now, key):
        """A timer fired: the tick, a link connector's, the behaviour's, the root's SYNC or
        a plan step's deadline (registry.py's slots); its token tells a stale one."""
        if key == TICK_KEY:
            return self.on_tick(now)
        slot = key_slot(key)
        token = key_token(key)
        out = self._out = []
        if slot < SLOT_PROBE:
            self._link().on_timer(now, slot, token, out)
        elif slot == SLOT_BEHAVIOUR:
            if self.runner is not None:
                self.runner.on_timer(now, token, out)
        elif slot == SLOT_SYNC:
            if self.neg is not None:
                self.neg.on_sync_timer(now, token, out)
        elif slot == SLOT_PLAN and self.plan is not None:
            self.plan.on_timer(now, token, out)
        elif slot == SLOT_MOTION and self.plan is not None:
            self.plan.on_ramp_timer(now, token, out)
        self._out = None
        return out

    def timer_armed(self, key):
        """Whether timer `key` is still the one armed in its slot: a host may drop a timer
        that is not, since on_timer would do nothing with it.  Only the link's timers are
        told apart (a handshake that succeeds replaces two or three); the others, and a
        link timer before the link exists, say True."""
        slot = key_slot(key)
        if slot < SLOT_PROBE and self.link is not None:
            return self.link.armed(slot, key_token(key))
        return True

    def on_line(self, now, c, level):
        """The neighbour's handshake line on c changed (link.py)."""
        out = self._out = []
        self._link().on_line(now, c, level, out)
        self._out = None
        return out

    def on_frame(self, now, c, data):
        """A frame arrived on c (link.py decodes it, drops copies, acknowledges)."""
        out = self._out = []
        self._link().on_frame(now, c, data, out)
        self._out = None
        return out

    def on_task(self, now, task):
        """A task given from outside: (task code, priority), or for reconfigure (code,
        priority, steps, then) (tasks.py, plan.py).  Before probing has settled it waits
        (the later of two at one priority, the higher of two priorities), so that the
        module's first tree spans every link it has."""
        out = self._out = [(NOTE, "task", task[:2])]
        if not self.prober.settled:
            waiting = self.pending
            if waiting is None or task[1] >= waiting[1]:
                self.pending = task
                waiting, task = task, waiting
            if task is not None:
                out.append((NOTE, "outranked", task[:2]))
            self._out = None
            return out
        self._take_task(now, task, out)
        self._out = None
        return out

    def on_dock(self, now, c, ok):
        """The host carried out (ok) or could not carry out our DOCK or UNDOCK on c."""
        out = self._out = []
        if self.plan is not None:
            self.plan.docked(now, c, ok, out)
        self._out = None
        return out

    def on_sense(self, now, c, reading):
        """The docking receiver of c was read (our SENSE): None, or (strength 0..255,
        horizontal and vertical bearing steps, positive: to the left and up)."""
        out = self._out = []
        if self.plan is not None:
            self.plan.sensed(now, c, reading, out)
        self._out = None
        return out

    def send(self, now, c, payload):
        """Application bytes to the neighbour on c (an APP frame: hosts, tests)."""
        out = self._out = []
        self._link().send(now, c, K_APP, payload, out)
        self._out = None
        return out

    # -- tasks and plans -------------------------------------------------------------------
    def _take_task(self, now, task, out):
        """Take up a task (code, priority[, plan, then]): negotiate it, and start its plan
        if it won."""
        taken = self._neg().give(now, task[0], task[1], out)
        if taken and len(task) > 2 and task[2]:
            self._plan().begin(now, task[2], task[3], task[1], out)

    def _settled(self, now, out):
        """Probing has found every neighbour: take up what waited for it, the task given
        and the trees heard of, the better first (the other is then outranked or beaten)."""
        task = self.pending
        self.pending = None
        neg = self.neg
        if task is not None and (neg is None or task[1] >= neg.heard_priority()):
            self._take_task(now, task, out)
            task = None
        if neg is not None:
            neg.replay_heard(now, out)
        if task is not None:
            self._take_task(now, task, out)

    def plan_finished(self, now, then, priority, out):
        """The plan is over: take up the task that follows it (a newer negotiation)."""
        self._neg().give(now, then, priority, out)

    def _plan(self):
        """This module's plan machine, made on first use."""
        if self.plan is None:
            self.plan = Plan(self)
        return self.plan

    def _neg(self):
        """This module's negotiation, made on first use."""
        neg = self.neg
        if neg is None:
            neg = self.neg = Negotiation(self)
        return neg

    def send_message(self, now, c, kind, payload, out):
        """Queue a message of `kind` to the neighbour on c (for the layers above)."""
        self._link().send(now, c, kind, payload, out)

    def _link(self):
        """This module's link layer, made on its first communication."""
        link = self.link
        if link is None:
            # A module that only probes never pays for these (a million modules fit).
            link = self.link = Link(self, self.p, self.prober.sigs, self.rng)
        return link

    # -- probing ---------------------------------------------------------------------------
    def _tick_changed(self, now, seen, acts):
        """CheckTopology saw something: PING the silent, take in the new, report a
        neighbour that changed without a gap (a hot swap), and take up what waited for
        probing to settle."""
        pr = self.prober
        old = pr.topo
        out = self._out = list(acts)
        ping, appeared, swapped, settling = pr.check(now, seen, out)
        if ping:
            for c in range(4):
                if ping >> c & 1:
                    out.append((NOTE, "suspect", c))
                    self._link().send(now, c, K_PING, b"", out)
        changed = bool(appeared)
        if changed:
            out.append(topology_note(old, pr.topo))
        if swapped:
            # The link layer needs no reset: frames are told apart by their senders'
            # signatures.  (A reset would drop a line the new partner may take for an
            # acknowledgement.)
            for c in range(4):
                if swapped >> c & 1:
                    out.append((NOTE, "swapped", c))
            changed = True
        if settling:
            self._settled(now, out)
            changed = False  # what it took up spans the links as they are now
        if changed and self.neg is not None:
            self.neg.topology_changed(now, out)
        self._out = None
        return out

    # -- callbacks of the link layer -------------------------------------------------------
    def link_signed(self, c, sig):
        """Link event: a frame on c carried the neighbour's signature `sig` (for probing)."""
        self.prober.hear(c, sig)

    def link_evidence(self, now, c):
        """Link event: the neighbour on c answered a handshake; probing takes it as
        evidence."""
        self.prober.answered(now, c, self._out)

    def link_delivered(self, now, c, kind):
        """Link event: a frame of `kind` on c was acknowledged (a plan's DONE goes on to the
        plan)."""
        self.prober.communicated(now, c)
        self.sent += 1
        if kind == K_PLAN_DONE and self.plan is not None:
            self.plan.delivered(now, c, kind, self._out)

    def link_received(self, now, c, kind, payload):
        """A new frame of `kind` arrived on c: decode it for its layer."""
        self.prober.received(now, c, self._out)
        self.received += 1
        out = self._out
        if kind == K_EXPLORE:
            m = decode_explore(payload)
            if m is not None:
                self._neg().on_explore(now, c, m[0], m[1], m[2], out)
                return
        elif kind == K_ECHO:
            m = decode_echo(payload)
            if m is not None:
                self._neg().on_echo(now, c, m[0], m[1], m[2], m[3], m[4], out)
                return
        elif kind == K_START:
            m = decode_start(payload)
            if m is not None:
                self._neg().on_start(
                    now, c, m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9], out
                )
                return
        elif kind == K_SYNC:
            m = decode_sync(payload)
            if m is not None:
                self._neg().on_sync(now, c, m[0], m[1], out)
                return
        elif kind == K_PLAN:
            m = decode_plan(payload)
            if m is not None:
                self._plan().on_plan(now, c, *m, out)
                return
        elif kind == K_MOVE:
            m = decode_move(payload)
            if m is not None:
                self._plan().on_move(now, c, *m, out)
                return
        elif kind == K_PLAN_DONE:
            m = decode_done(payload)
            if m is not None:
                self._plan().on_done(now, c, *m, out)
                return
        elif kind == K_APP:
            out.append((NOTE, "app", (c, payload)))
            return
        elif kind == K_PING:
            return
        self.bad_frames += 1  # a kind we do not know, or a payload of the wrong size
        out.append((NOTE, "bad_frame", c))

    def link_stamp(self, now, kind, payload, transit):
        """The payload of a frame that leaves now, with its time fields filled in."""
        if kind in STAMPED_KINDS and self.neg is not None:
            return stamp(payload, self.neg.stamp_age(now, transit))
        if kind == K_MOVE and self.plan is not None:
            return stamp_wait(payload, self.plan.move_wait(now, transit))
        return payload

    def link_absent(self, now, c):
        """Nobody answered on c: if it was active, the topology changed."""
        pr = self.prober
        out = self._out
        old = pr.topo
        was_active = pr.gone(now, c, out)
        out.append((NOTE, "absent", c))
        if was_active:
            if self.link is not None:
                self.link.reset(c, out)
            out.append(topology_note(old, pr.topo))
            if self.neg is not None:
                self.neg.topology_changed(now, out)

    def link_retry(self, now, c, kind):
        """Link event: a frame of `kind` on c was lost and is tried again; NOTE retry."""
        self._out.append((NOTE, "retry", (c, kind)))

    def link_gave_up(self, now, c, kind):
        """A frame was lost max_tries times to a neighbour that still answers.  A lost
        negotiation message would leave its tree waiting for ever: negotiate again, as
        after a change (a SYNC is re-sent anyway, a plan step times out)."""
        out = self._out
        out.append((NOTE, "gave_up", (c, kind)))
        if (kind == K_EXPLORE or kind == K_ECHO or kind == K_START) and self.neg is not None:
            self.neg.topology_changed(now, out)

    def link_bad_frame(self, now, c):
        """Link event: a frame on c failed its check and was dropped; NOTE bad_frame."""
        self.bad_frames += 1
        self._out.append((NOTE, "bad_frame", c))

    # -- behaviours (D-BEST) ---------------------------------------------------------------
    def hop_time(self, payload_bytes):
        """Local seconds a message of this payload takes to cross one link."""
        return self.p.t3 + self.p.frame_time(payload_bytes + OVERHEAD)

    def behaviour_start(self, now, neg, out):
        """The component agreed: select this module's behaviour and run it in step.  Under
        reconfigure a module that a plan's motion has posed keeps its pose."""
        if neg.task == RECONFIGURE and self.posed:
            self.behaviour_stop()
            out.append((NOTE, "posed", None))
            return
        if neg.task != RECONFIGURE:
            self.posed = False
            if self.plan is not None:
                self.plan.abandon(now, out)
        choice = self.rules.select(neg.task, neg.gait, neg.role, neg.axial, neg.total)
        runner = self.runner
        if runner is not None:
            runner.stop()
        if choice is None:
            return
        index, phase = choice
        behaviour = self.rules.behaviours[index]
        if len(behaviour[2]) == 1 and len(behaviour[3]) == 1:
            # A constant pose needs no cycle: take it and be done (no runner, no timer).
            out.append((NOTE, "behaviour", (index, phase, 0.0)))
            self.move_joint(PITCH, behaviour[2][0], out)
            self.move_joint(YAW, behaviour[3][0], out)
            return
        if runner is None:
            runner = self.runner = Runner(self)
        runner.run(now, index, behaviour, phase, neg.ref + neg.lead, out)

    def behaviour_resync(self, now, start, out):
        """The time reference moved (SYNC): the running behaviour follows it."""
        if self.runner is not None:
            self.runner.resync(now, start, out)

    def behaviour_stop(self):
        """Stop the running behaviour, if any (a new negotiation began)."""
        if self.runner is not None:
            self.runner.stop()

    # -- actuators ---------------------------------------------------------------------------
    def move_joint(self, joint, step, out):
        """A JOINT action, if the joint is not there already."""
        step = clamp_step(step)
        if joint == PITCH:
            if step == self.pitch:
                return
            self.pitch = step
        else:
            if step == self.yaw:
                return
            self.yaw = step
        out.append((JOINT, joint, step))

"""Decision rules: (task, gait, role) -> behaviour, identical on every module.

The table is plain tuples so that it can be burnt into a module's firmware; hosts build it
from a rule file (conro.rules loads and validates YAML).  The controller asks it two things:

* gait_for(verdict, counts): the gait code of a component.  A user rule may name a gait for
  counts whose built-in verdict is hold (a shape SPEC section 6 does not cover).
* select(task, gait, role, axial, total): the first rule that matches gives the behaviour
  and the module's phase, in cycles:

      phase = base + axial·a + index·i + side·s + seg·g + (axial / total)·f

  where axial is the module's signed offset along axial links from the root, index its
  spine place (or that of its leg's hip), side 0 left / 1 right, seg its leg or end
  segment.  Relative offsets are enough: a common shift of every phase changes nothing.

A behaviour is (name, period, pitch steps, yaw steps): the joint targets at evenly spaced
moments of one cycle (a list of one element is a constant).
"""

ANY = -1

# A rule: (task, gait, role, side, seg_min, seg_max, behaviour index, coefficients)
# coefficients: (base, axial, index, side, seg, fraction)
# A shape rule: (modules, links, lateral, spines, gait code); ANY matches every value.


class RuleTable:
    __slots__ = ("gaits", "behaviours", "rules", "shapes", "_for")

    def __init__(self, gaits, behaviours, rules, shapes=()):
        self.gaits = tuple(gaits)
        self.behaviours = tuple(behaviours)
        self.rules = tuple(rules)
        self.shapes = tuple(shapes)
        # (task, gait) -> the rules that can match it, in their order: made on first use
        # (every module of a component asks for the same pair; a table has a dozen rules)
        self._for = {}

    def gait_for(self, verdict, modules, links, lateral, spines):
        if verdict != 0:
            return verdict
        for m, e, lat, s, gait in self.shapes:
            if (
                (m == ANY or m == modules)
                and (e == ANY or e == links)
                and (lat == ANY or lat == lateral)
                and (s == ANY or s == spines)
            ):
                return gait
        return 0

    def select(self, task, gait, role, axial, total):
        """(behaviour index, phase in [0, 1)) of the first matching rule, or None."""
        rules = self._for.get((task, gait))
        if rules is None:
            rules = self._for[task, gait] = tuple(
                rule
                for rule in self.rules
                if (rule[0] == ANY or rule[0] == task) and (rule[1] == ANY or rule[1] == gait)
            )
        r, side, seg, index = role
        for _, _, rr, sd, lo, hi, beh, k in rules:
            if rr != ANY and rr != r:
                continue
            if sd != ANY and sd != side:
                continue
            if seg < lo or seg > hi:
                continue
            phase = k[0] + axial * k[1] + index * k[2] + side * k[3] + seg * k[4]
            if k[5] and total:
                phase += k[5] * axial / total
            return beh, phase % 1.0
        return None


def hold_table(gait_names):
    """A table with one behaviour, hold (straight joints), for every case."""
    return RuleTable(
        gait_names,
        (("hold", 1.0, (127,), (127,)),),
        ((ANY, ANY, ANY, ANY, 0, 65535, 0, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)),),
    )

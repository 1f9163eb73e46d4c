"""The probing part of `conro demo`: the quadruped is split at its spine and rejoined.

Runs the simulator with probing only (negotiation and gaits come with later layers),
prints who detected which change and how fast, and writes the trace as JSON lines.
"""

from ..core.params import LinkParams
from .build import make_world, schedule
from .observer import mask_letters

CUT, JOIN, END = 5.0, 10.0, 15.0


def run_probing_demo(outdir, seed=7):
    params = LinkParams()
    world = make_world("quadruped", params=params, seed=seed)
    schedule(world, CUT, "detach", "s1.f-s2.b")
    schedule(world, JOIN, "attach", "s1.f-s2.b")
    world.run(END)
    print(f"probing: period {params.probe_period} s; spine cut at {CUT} s, rejoined at {JOIN} s")
    for t, name, old, new in world.obs.detections:
        if t < CUT:
            continue
        since = JOIN if t >= JOIN else CUT
        print(
            f"  {t:7.3f} s  {name:<3} connectors {mask_letters(old) or '-':<4} -> "
            f"{mask_letters(new) or '-':<4} ({(t - since) / params.probe_period:.2f} periods "
            f"after the change)"
        )
    wrong = [
        n for n in world.live_modules() if world.controller(n).topology != world.true_topology(n)
    ]
    print(f"  every module's view equals the true links: {'yes' if not wrong else wrong}")
    print(f"  events: {world.events}, probing pulses delivered: {world.pulses}")
    world.obs.write(outdir / "probing-trace.jsonl")
    return world

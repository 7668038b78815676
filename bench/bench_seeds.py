"""Cost of S vmapped seeds against one seed for the compiled training program (steady state).

    python bench/bench_seeds.py --seeds 5 [--devices 1,2] [--config configs/pointmass_1d_time.yaml] [--set k=v ...]

Builds the program for 1 and for S seeds, AOT-compiles each chunk (compile time reported separately),
runs it once to warm up and then times ``--repeats`` chunks; prints seconds per chunk, TD3 updates/s and
the S-seed / 1-seed cost ratio. ``--devices`` lists device counts for the S-seed program: the seed axis
is split over that many devices as ``asp-jax train --devices`` does (on CPU, host devices, each running
its seeds on its own thread; the count used is the largest divisor of S not above it).
"""

from __future__ import annotations

import argparse
import time

DEFAULTS = ["curriculum.name=random", "train.num_envs=10", "train.eval_every=50", "td3.train_freq_unit=episode",
            "td3.train_freq=50"]


def time_chunk(cfg, repeats: int, devices: int = 1) -> dict:
    import jax
    import numpy as np

    from asp_jax import train

    prog, mesh = train.build_sharded(cfg, devices)
    seeds = train.place(train.seed_array(cfg), mesh)
    state = train.init_state(prog, mesh, seeds)
    compiled, compile_s = train.compile_chunk(prog, state, seeds, mesh)
    state, out = compiled(state, seeds)
    jax.block_until_ready(out)
    t0 = time.perf_counter()
    for _ in range(repeats):
        state, out = compiled(state, seeds)
    jax.block_until_ready(out)
    dt = (time.perf_counter() - t0) / repeats
    updates = float(np.sum(out["iter"]["td3_updates"]))
    return {"seeds": cfg.train.seeds, "devices": mesh.size, "compile_s": compile_s, "chunk_s": dt,
            "updates_per_s": updates / dt}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default="configs/pointmass_1d_time.yaml")
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--set", dest="overrides", action="append", default=[])
    p.add_argument("--devices", default="1", help="comma-separated device counts for the S-seed program")
    p.add_argument("--quick", action="store_true", help="2 seeds, 1 repeat")
    a = p.parse_args(argv)
    if a.quick:
        a.seeds, a.repeats = 2, 1
    counts = [int(d) for d in a.devices.split(",")]
    from asp_jax import sharding

    sharding.set_host_devices(max(counts))  # before jax starts its CPU backend
    from asp_jax import config as C
    from asp_jax import train

    base = C.load(a.config, DEFAULTS + a.overrides)
    one = time_chunk(base.replace(**{"train.seeds": 1}), a.repeats)
    results = [one] + [time_chunk(base.replace(**{"train.seeds": a.seeds}), a.repeats, d) for d in counts]
    for r in results:
        print(f"S={r['seeds']} on {r['devices']} device(s): compile {r['compile_s']:.1f} s, "
              f"chunk {r['chunk_s']:.2f} s, "
              f"{r['updates_per_s']:.0f} TD3 updates/s (all seeds), cost {r['chunk_s'] / one['chunk_s']:.2f}x one seed")
    print(f"fusion emitters: {train.compiler_options(base)}")


if __name__ == "__main__":
    main()

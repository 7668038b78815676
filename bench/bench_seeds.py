"""Cost of S vmapped seeds against one seed for the compiled training program (steady state).

    python bench/bench_seeds.py --seeds 5 [--config configs/pointmass_1d_time.yaml] [--set k=v ...]

Builds the program for 1 and for S seeds, AOT-compiles each chunk (compile time reported separately),
runs it once to warm up and then times ``--repeats`` chunks; prints seconds per chunk, TD3 updates/s and
the S-seed / 1-seed cost ratio.
"""

from __future__ import annotations

import argparse
import time

import jax
import jax.numpy as jnp
import numpy as np

from asp_jax import config as C
from asp_jax import train
from asp_jax.program import Program

DEFAULTS = ["curriculum.name=random", "train.num_envs=10", "train.eval_every=50", "td3.train_freq_unit=episode",
            "td3.train_freq=50"]


def time_chunk(cfg: C.Config, repeats: int) -> dict:
    prog = Program.build(cfg)
    seeds = jnp.arange(cfg.train.seeds, dtype=jnp.int32)
    state = jax.jit(jax.vmap(prog.init))(seeds)
    compiled, compile_s = train.compile_chunk(prog, state, seeds)
    state, out = compiled(state, seeds)
    jax.block_until_ready(out)
    t0 = time.perf_counter()
    for _ in range(repeats):
        state, out = compiled(state, seeds)
    jax.block_until_ready(out)
    dt = (time.perf_counter() - t0) / repeats
    updates = float(np.sum(out["iter"]["td3_updates"]))
    return {"seeds": cfg.train.seeds, "compile_s": compile_s, "chunk_s": dt, "updates_per_s": updates / dt}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default="configs/pointmass_1d_time.yaml")
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--set", dest="overrides", action="append", default=[])
    p.add_argument("--quick", action="store_true", help="2 seeds, 1 repeat")
    a = p.parse_args(argv)
    if a.quick:
        a.seeds, a.repeats = 2, 1
    base = C.load(a.config, DEFAULTS + a.overrides)
    one = time_chunk(base.replace(**{"train.seeds": 1}), a.repeats)
    many = time_chunk(base.replace(**{"train.seeds": a.seeds}), a.repeats)
    for r in (one, many):
        print(f"S={r['seeds']}: compile {r['compile_s']:.1f} s, chunk {r['chunk_s']:.2f} s, "
              f"{r['updates_per_s']:.0f} TD3 updates/s (all seeds)")
    print(f"cost of {a.seeds} seeds / 1 seed: {many['chunk_s'] / one['chunk_s']:.2f}x "
          f"(fusion emitters: {train.compiler_options(base)})")


if __name__ == "__main__":
    main()

"""What prioritized replay costs Bob: one iteration's update phase (``Program.bob_updates``, 1,500 updates) of
``configs/ur3e_sparse_asp.yaml`` against ``configs/ur3e_sparse_asp_per.yaml`` (the same config with prioritized
replay and the recency bias), one seed on a full buffer of random rows, the two timed in alternation.

    python bench/bench_per.py [--pairs 5] [--json PATH]

Prints one JSON line: the median seconds of each, updates/s and the ratio, every pair, the load average.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402

from asp_jax import config as C  # noqa: E402
from asp_jax.agents import td3  # noqa: E402
from asp_jax.program import Program  # noqa: E402
from bench.bench_learner import filled_buffer  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def update_phase(config: str):
    """A compiled call of one iteration's update phase, and its update count."""
    cfg = C.load(REPO / config, ["train.seeds=1"])
    prog = Program.build(cfg)
    key = jax.random.PRNGKey(0)
    bob = jax.jit(lambda k: td3.init(prog.bob_spec, k))(key)
    buf = jax.jit(lambda k: filled_buffer(prog, k))(key)
    steps, freq = jnp.int32(1000), jnp.float32(cfg.td3.train_freq)
    f = jax.jit(lambda b, buf, k: prog.bob_updates(b, buf, None, k, steps, freq))
    n = int(jax.block_until_ready(f(bob, buf, key))[2]["td3_updates"])
    return (lambda i: jax.block_until_ready(f(bob, buf, jax.random.PRNGKey(i)))), n


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pairs", type=int, default=5)
    p.add_argument("--json", help="also write the row to this file")
    a = p.parse_args(argv)
    (uni, n_u), (per, n_p) = (update_phase(f"configs/ur3e_sparse_asp{x}.yaml") for x in ("", "_per"))
    pairs = []
    for i in range(a.pairs):
        t0 = time.perf_counter()
        uni(i)
        t1 = time.perf_counter()
        per(i)
        pairs.append((t1 - t0, time.perf_counter() - t1))
    tu, tp = statistics.median(x for x, _ in pairs), statistics.median(y for _, y in pairs)
    row = {"updates": n_u, "uniform_s": round(tu, 3), "prioritized_s": round(tp, 3),
           "uniform_updates_per_s": round(n_u / tu, 1), "prioritized_updates_per_s": round(n_p / tp, 1),
           "prioritized_over_uniform_time": round(tp / tu, 3),
           "pairs_s": [[round(x, 3), round(y, 3)] for x, y in pairs],
           "load": round(os.getloadavg()[0], 2)}
    print(json.dumps(row))
    if a.json:
        Path(a.json).write_text(json.dumps(row) + "\n")


if __name__ == "__main__":
    main()

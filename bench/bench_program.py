"""Throughput of the whole compiled training program on the UR3e: B parallel slots x S seeds.

    python bench/bench_program.py [--config configs/ur3e_sparse_asp.yaml] [--envs 16,64,256] [--seeds 1,2,4,8]
                                  [--devices auto|N] [--set k=v ...] [--quick]

For every (B, S): builds the program with ``train.num_envs = B`` and one iteration per chunk
(``train.eval_every = B``), AOT-compiles the chunk (compile time reported separately), runs it once to
warm up, then times ``--repeats`` chunks. A chunk is one self-play iteration (Alice's B episodes, Bob's B
episodes, Alice's PPO update, Bob's TD3 updates) plus one evaluation (``train.eval_goals`` episodes).
Prints self-play episodes/s (Bob's episodes, all seeds) and env steps/s (Alice + Bob, all seeds; the
evaluation's steps are not counted), and each row's cost against the B, 1-seed row of the same run.

Seeds are split over one CPU device per seed (``--devices auto``, what ``asp-jax train`` does), set up
before jax starts. The defaults shorten Bob's updates (``td3.train_freq=5`` per episode instead of the
thesis's 75) so the grid fits in minutes; pass ``--set td3.train_freq=75`` for the thesis rate.
"""

from __future__ import annotations

import argparse
import json
import time

DEFAULTS = ["td3.train_freq=5", "td3.train_freq_unit=episode", "train.eval_goals=10"]


def measure(cfg, repeats: int, devices: int) -> dict:
    import jax
    import numpy as np

    from asp_jax import train

    prog, mesh = train.build_sharded(cfg, devices)
    seeds = train.place(train.seed_array(cfg), mesh)
    state = train.init_state(prog, mesh, seeds)
    compiled, compile_s = train.compile_chunk(prog, state, seeds, mesh)
    state, out = compiled(state, seeds)
    jax.block_until_ready(out)
    steps0 = float(np.sum(out["env_steps"]) + np.sum(out["teacher_env_steps"]))
    t0 = time.perf_counter()
    for _ in range(repeats):
        state, out = compiled(state, seeds)
    jax.block_until_ready(out)
    dt = (time.perf_counter() - t0) / repeats
    steps = (float(np.sum(out["env_steps"]) + np.sum(out["teacher_env_steps"])) - steps0) / repeats
    episodes = cfg.train.num_envs * cfg.train.seeds
    return {"B": cfg.train.num_envs, "seeds": cfg.train.seeds, "devices": mesh.size, "compile_s": round(compile_s, 1),
            "chunk_s": round(dt, 3), "episodes_per_s": round(episodes / dt, 1), "env_steps_per_s": round(steps / dt),
            "td3_updates_per_chunk": int(np.sum(out["iter"]["td3_updates"]))}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default="configs/ur3e_sparse_asp.yaml")
    p.add_argument("--envs", default="16,64,256", help="comma-separated B values")
    p.add_argument("--seeds", default="1,2,4,8", help="comma-separated seed counts")
    p.add_argument("--devices", default="auto", help="auto = one device per seed; or a fixed count")
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--set", dest="overrides", action="append", default=[])
    p.add_argument("--json", help="also write the rows to this file")
    p.add_argument("--quick", action="store_true", help="B = 4, seeds 1 and 2, short episodes, 1 repeat")
    a = p.parse_args(argv)
    envs = [int(x) for x in a.envs.split(",")]
    seed_counts = [int(x) for x in a.seeds.split(",")]
    extra = []
    if a.quick:
        envs, seed_counts, a.repeats = [4], [1, 2], 1
        extra = ["td3.max_steps=20", "ppo.max_steps=20", "td3.hidden=32", "ppo.hidden=32", "td3.buffer_size=5000",
                 "td3.batch_size=32", "train.eval_goals=2"]
    from asp_jax import sharding

    n_dev = max(seed_counts) if a.devices == "auto" else int(a.devices)
    sharding.set_host_devices(n_dev)  # before jax starts its CPU backend
    from asp_jax import config as C
    from asp_jax import train

    rows = []
    for B in envs:
        ref = None
        for S in seed_counts:
            over = DEFAULTS + extra + a.overrides + [f"train.num_envs={B}", f"train.eval_every={B}",
                                                     f"train.episodes={B * (a.repeats + 1)}", f"train.seeds={S}"]
            cfg = C.load(a.config, over)
            r = measure(cfg, a.repeats, S if a.devices == "auto" else n_dev)
            ref = ref or r
            r["cost_vs_1_seed"] = round(r["chunk_s"] / ref["chunk_s"], 2)
            rows.append(r)
            print(f"B={B:4d} S={S} devices={r['devices']}: compile {r['compile_s']:6.1f} s | chunk "
                  f"{r['chunk_s']:7.3f} s | {r['episodes_per_s']:8.1f} episodes/s | {r['env_steps_per_s']:9,d} "
                  f"env steps/s | {r['cost_vs_1_seed']:.2f}x the 1-seed chunk", flush=True)
    print(f"config {a.config}, overrides {DEFAULTS + extra + a.overrides}, fusion emitters "
          f"{train.compiler_options(cfg)}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()

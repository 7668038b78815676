"""Compile time, part by part, of the training program (issue 39): for each part of one seed's chunk,
the seconds to trace and lower it, to compile it (XLA, no persistent cache), the size of its optimised
HLO (instructions), and its run time with XLA's CPU fusion emitters on and off.

    python bench/bench_compile.py [--config configs/ur3e_sparse_her_fast.yaml] [--seeds 1] [--set k=v ...]
                                  [--parts init,rollout,updates,her,eval,diversity,chunk] [--json FILE]

Parts (each ``jax.vmap``-ed over the seeds and jitted on its own, as the chunk composes them):
- ``init``: ``Program.init`` (at backend optimisation level 0, as ``train.init_state`` compiles it);
- ``rollout``: the teacher's proposal and Bob's B episodes into his replay (the first half of ``iteration``);
- ``updates``: Bob's updates of one iteration (``Program.bob_updates``);
- ``her``: one minibatch (``Program.sample_minibatch``: uniform indices, HER relabelling);
- ``eval``: the evaluation (``Program.evaluate``);
- ``diversity``: the goal-diversity metrics of one chunk's goals;
- ``chunk``: the whole chunk as ``train.compile_chunk`` builds it.
Run time: the median of ``--repeats`` calls after one warm-up call, on a state after one chunk (a
non-empty replay, so the updates run). The persistent compilation cache is off for the whole process.
"""

from __future__ import annotations

import argparse
import json
import os
import time

os.environ["JAX_COMPILATION_CACHE_DIR"] = ""  # cold: every compile is measured


def parts(prog):
    """name -> (function of (state, seeds), compile options beyond the fusion-emitter choice)."""
    import jax

    from asp_jax import diversity, replay
    from asp_jax.agents import td3
    from asp_jax.rollout import bob_episode, bob_rows

    env, B = prog.env, prog.num_envs

    def rollout(st, seed):
        k_init, k_goal, k_reset, k_alice, k_bob = jax.random.split(st.key, 5)
        inits = prog._initial_states(k_init)
        random_goals = jax.vmap(env.sample_goal)(jax.random.split(k_goal, B))
        reset_keys = jax.random.split(k_reset, B)
        goals, _, _ = prog.teacher.propose(st.teacher, st.bob, st.buffer, inits, random_goals, reset_keys, k_alice)
        s = jax.vmap(lambda k, q, g: env.reset(k, init=q, goal=g))(reset_keys, inits, goals)
        act = lambda o, k: td3.act(prog.bob_spec, st.bob, o, k)
        traj, res, _ = jax.vmap(lambda s, g, k: bob_episode(env, act, s, g, prog.cfg.td3.max_steps, k))(
            s, goals, jax.random.split(k_bob, B))
        return replay.add_trajectories(st.buffer, bob_rows(traj, res, goals), traj.mask)

    def updates(st, seed):
        return prog.bob_updates(st.bob, st.buffer, st.teacher, st.key, st.env_steps, st.train_freq)[::2]

    def her(st, seed):
        return prog.sample_minibatch(st.buffer, st.teacher, st.key)[0]

    def evaluate(st, seed):
        return prog.evaluate(st, seed, st.evaluations)

    def div(st, seed):
        g = jax.vmap(env.sample_goal)(jax.random.split(st.key, prog.cfg.train.eval_every))
        n = g.shape[0]
        return diversity.goal_metrics(prog.goal_grid, g, jax.numpy.zeros(n, bool), jax.numpy.zeros(n, bool))

    return {"rollout": rollout, "updates": updates, "her": her, "eval": evaluate, "diversity": div}


def hlo_instructions(compiled) -> int:
    return sum(1 for line in compiled.as_text().splitlines() if " = " in line)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default="configs/ur3e_sparse_her_fast.yaml")
    p.add_argument("--seeds", type=int, default=1)
    p.add_argument("--parts", default="init,rollout,updates,her,eval,diversity,chunk")
    p.add_argument("--emitters", default="on,off", help="which fusion-emitter settings to time")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--set", dest="overrides", action="append", default=[])
    p.add_argument("--xla", action="append", default=[], metavar="OPTION=VALUE",
                   help="an extra XLA compile option for every part but init, e.g. xla_backend_optimization_level=1")
    p.add_argument("--json", help="also write the rows to this file")
    a = p.parse_args(argv)
    extra = {k: (int(v) if v.lstrip("-").isdigit() else v == "true" if v in ("true", "false") else v)
             for k, v in (o.split("=", 1) for o in a.xla)}
    from asp_jax import sharding

    sharding.set_host_devices(a.seeds)
    import jax
    import numpy as np

    from asp_jax import _runtime, train
    from asp_jax import config as C

    cfg = C.load(a.config, a.overrides + [f"train.seeds={a.seeds}"])
    prog, mesh = train.build_sharded(cfg, a.seeds)
    seeds = train.place(train.seed_array(cfg), mesh)
    t0 = time.perf_counter()
    state = train.init_state(prog, mesh, seeds)
    jax.block_until_ready(state)
    init_total = time.perf_counter() - t0
    chunk_fn, chunk_compile = train.compile_chunk(prog, state, seeds, mesh)
    state, _ = chunk_fn(state, seeds)  # a filled replay for the parts below
    jax.block_until_ready(state)
    known = _runtime.fusion_emitters_option_known()
    settings = [s for s in a.emitters.split(",") if known or s == "off"]
    fns = parts(prog)
    rows = []
    for name in a.parts.split(","):
        row = {"part": name, "seeds": a.seeds}
        if name == "init":
            f = jax.jit(jax.vmap(prog.init))
            t = time.perf_counter()
            with _runtime.serial_cpu_qr():
                lowered = f.lower(seeds)
            row["lower_s"] = time.perf_counter() - t
            t = time.perf_counter()
            compiled = lowered.compile(compiler_options=train.INIT_COMPILER_OPTIONS)
            row["compile_s"] = time.perf_counter() - t
            row["hlo_instructions"] = hlo_instructions(compiled)
            row["init_state_total_s"] = init_total
            rows.append(row)
            print(json.dumps(row), flush=True)
            continue
        if name == "chunk":
            f = jax.jit(jax.vmap(prog.chunk), donate_argnums=0)
        else:
            f = jax.jit(jax.vmap(fns[name]))
        t = time.perf_counter()
        with _runtime.serial_cpu_qr():
            lowered = f.lower(state, seeds)
        row["lower_s"] = time.perf_counter() - t
        for s in settings:
            opts = ({"xla_cpu_use_fusion_emitters": s == "on"} if known else {}) | extra
            t = time.perf_counter()
            compiled = lowered.compile(compiler_options=opts)
            row[f"compile_s_{s}"] = time.perf_counter() - t
            row[f"hlo_instructions_{s}"] = hlo_instructions(compiled)
            times = []
            for _ in range(a.repeats + 1):
                if name == "chunk":
                    state = jax.tree.map(lambda x: x.copy(), state)
                t = time.perf_counter()
                out = compiled(state, seeds)
                jax.block_until_ready(out)
                times.append(time.perf_counter() - t)
                if name == "chunk":
                    state = out[0]
            row[f"run_s_{s}"] = float(np.median(times[1:]))
        row = {k: round(v, 3) if isinstance(v, float) else v for k, v in row.items()}
        rows.append(row)
        print(json.dumps(row), flush=True)
    print(json.dumps({"config": a.config, "overrides": a.overrides, "xla": extra,
                      "train_chunk_compile_s": round(chunk_compile, 1),
                      "versions": {k: train.versions()[k] for k in ("jax", "jaxlib")}}))
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()

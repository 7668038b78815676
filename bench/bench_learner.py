"""Bob's learner against this machine's limit: TD3 updates alone, and one training chunk split into parts.

    python bench/bench_learner.py [--quick] [--part updates|profile|options|all] [--json PATH]
    asp-jax bench learner [--quick] ...

(a) ``updates``: the TD3 update phase alone at the thesis's sizes ([256, 256] at batch 64 and 128, as
    the sparse UR3e configs; [512, 512] at batch 128, as the dense ones), on a buffer of random rows:
    - ``bare``: ``td3.update_many`` (a ``lax.scan`` of ``td3.update`` on uniform minibatches), one seed on
      one device: the reference, a plain TD3 loop as any JAX TD3 would write it;
    - ``program``: the training program's own update phase (``Program.bob_updates``, HER sampling of the
      UR3e config included) for S seeds under ``vmap``, both of its loops (``block``: the static
      ``td3.update_block`` loop the UR3e configs use; ``general``: the loop with a traced update count
      and ``td3.update``'s ``lax.cond`` delay, used for ``train_freq_unit: step`` and sweeps over
      ``td3.train_freq``), on 1 device and on one host device per seed, with XLA's CPU fusion emitters
      off (what MJX needs, so what a UR3e program gets) and on.
    Each row gives updates/s (all seeds) and achieved GFLOP/s, counted from the matmuls of one update
    (``update_flops``), next to the FP32 matmul peak measured in the same process: one large matmul
    (1024^3, all cores) and the update's own shape ([batch, hidden] x [hidden, hidden]) back to back.
(b) ``profile``: one chunk (``train.eval_every`` episodes per seed) of ``configs/ur3e_sparse_her.yaml``
    and ``configs/ur3e_sparse_asp.yaml`` with their seeds as ``asp-jax train`` lays them out, split into
    Bob's updates (the full chunk minus the same chunk compiled with ``td3.train_freq=0``), of which
    minibatch sampling (HER relabelling included) is timed alone, Alice's PPO update (timed alone on
    an iteration's batch shape), the evaluation (timed alone) and the rollouts with the replay writes
    (the rest).

(c) ``options`` (issue 42): for each trial of ``--space`` (default ``configs/sweeps/ur3e_parallel.yaml``, Bob's
    learner options on top of ``configs/ur3e_sparse_her_fast.yaml``), the FLOPs of one update as XLA counts
    them (``cost_analysis`` of one ``td3.update_block``, divided by ``policy_delay``: matmuls, C51's
    projection and softmaxes, LayerNorm, the normaliser; HER and n-step sampling not included), the
    program's update phase for 5 seeds (updates/s, HER and n-step sampling included) and the GFLOP/s it
    reaches, next to the matmul peak measured in the same process.

Times are medians of ``--repeats`` calls after a warm-up call (minimum in brackets); the machine's load
average is printed with every figure, since other work on the cores changes them.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import statistics
import sys
import time
from pathlib import Path

SIZES = [(256, 64), (256, 128), (512, 128)]  # (hidden, batch): Table 7.2 / B.4-B.8, and B.1-B.3
QUICK_SIZES = [(32, 16)]


def load() -> float:
    return round(os.getloadavg()[0], 2)


def timed(fn, args, repeats: int, chain: bool = True):
    """(median s, min s, last output) per call of ``fn(*args)`` after one warm-up call; the first
    argument may be donated: it is replaced by the call's first output."""
    import jax

    out = fn(*args)
    jax.block_until_ready(out)
    times = []
    for _ in range(repeats):
        args = (out[0], *args[1:]) if chain else args
        t0 = time.perf_counter()
        out = fn(*args)
        jax.block_until_ready(out)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), out


def update_flops(obs_dim: int, action_dim: int, hidden: int, layers: int, batch: int, policy_delay: int) -> float:
    """Matmul FLOPs of one TD3 update (2 per multiply-add). A forward pass of the actor costs F_a, of one
    critic F_c; a backward pass twice its forward. Critic step: target actor + twin target critics + twin
    critics forward and backward = F_a + 8 F_c. Actor step (every ``policy_delay``-th): actor forward
    and backward, Q_1 forward and its input gradient = 3 F_a + 2 F_c."""
    def mlp(n_in, n_out):
        dims = [n_in] + [hidden] * layers + [n_out]
        return 2.0 * batch * sum(a * b for a, b in zip(dims[:-1], dims[1:]))

    f_a, f_c = mlp(obs_dim, action_dim), mlp(obs_dim + action_dim, 1)
    return f_a + 8 * f_c + (3 * f_a + 2 * f_c) / policy_delay


def matmul_peak(repeats: int, hidden: int, batch: int, quick: bool) -> dict:
    """FP32 GFLOP/s of one large square matmul (all cores) and of the update's own layer shape."""
    import jax
    import jax.numpy as jnp

    out = {}
    n = 256 if quick else 1024
    a = jax.random.normal(jax.random.PRNGKey(0), (n, n))
    f = jax.jit(lambda x: (x @ a) * 1e-3)
    med, best, _ = timed(lambda x: (f(x),), (a,), repeats)
    out["square"] = {"n": n, "gflops": round(2 * n ** 3 / best / 1e9, 1)}
    reps = 200
    w = jax.random.normal(jax.random.PRNGKey(1), (hidden, hidden)) / hidden
    x0 = jax.random.normal(jax.random.PRNGKey(2), (batch, hidden))
    g = jax.jit(lambda x: (jax.lax.fori_loop(0, reps, lambda i, y: jnp.tanh(y @ w), x),))
    med, best, _ = timed(g, (x0,), repeats)
    layer_flops = 2 * batch * hidden * hidden * reps
    out["layer"] = {"shape": [batch, hidden, hidden], "gflops": round(layer_flops / best / 1e9, 1)}
    return out


# -- (a) the update phase -------------------------------------------------------------------------


def ur3e_program(hidden: int, batch: int, seeds: int, quick: bool, traced: bool = False):
    from asp_jax import config as C
    from asp_jax.program import Program

    over = {"td3.hidden": hidden, "td3.batch_size": batch, "train.seeds": seeds,
            "td3.buffer_size": 20_000 if quick else 200_000}
    cfg = C.load("configs/ur3e_sparse_her.yaml", over)
    return dataclasses.replace(Program.build(cfg), traced_train_freq=traced)


def filled_buffer(prog, key):
    """A replay buffer full of random rows in the layout of Bob's replay (episodes of 50 steps)."""
    import jax
    import jax.numpy as jnp

    from asp_jax import replay
    from asp_jax.program import bob_example

    ex = bob_example(prog.env)
    cap = prog.cfg.td3.buffer_size
    buf = replay.init(cap, ex, check=False, prioritized=prog.cfg.td3.prioritized)
    ks = jax.random.split(key, len(ex))
    rows = {k: jax.random.normal(kk, (cap,) + v.shape).astype(v.dtype) for (k, v), kk in zip(ex.items(), ks)}
    rows["ep_t"] = (jnp.arange(cap) % 50).astype(jnp.int32)
    rows["ep_len"] = jnp.full((cap,), 50, jnp.int32)
    rows["terminal"] = jnp.zeros((cap,), bool)
    return replay.add(buf, rows, jnp.ones((cap,), bool))


def program_updates(prog, devices: int, emitters: bool, repeats: int) -> dict:
    """Updates/s of ``prog.bob_updates`` for all its seeds, the seed axis over ``devices`` devices."""
    import jax
    import jax.numpy as jnp

    from asp_jax import sharding
    from asp_jax.agents import td3

    S = prog.cfg.train.seeds
    mesh = sharding.train_mesh(S, 1, devices)
    lead = sharding.leading_axis_sharding
    seeds = jnp.arange(S, dtype=jnp.int32)

    def init(seed):
        key = jax.random.PRNGKey(seed)
        return td3.init(prog.bob_spec, key), filled_buffer(prog, key)

    init_v = jax.vmap(init)
    bob, buf = jax.jit(init_v, out_shardings=lead(mesh, jax.eval_shape(init_v, seeds)))(seeds)
    keys = jax.vmap(jax.random.PRNGKey)(seeds + 100)
    steps = jnp.full((S,), prog.cfg.train.num_envs * 50, jnp.int32)
    freq = jnp.full((S,), prog.cfg.td3.train_freq, jnp.float32)

    def phase(b, buffer, key, n_steps, f):
        b, _, m = prog.bob_updates(b, buffer, None, key, n_steps, f)
        return b, m["td3_updates"]

    fn = jax.vmap(phase)
    args = (bob, buf, keys, steps, freq)
    sh = lead(mesh, args)
    compiled = jax.jit(fn, in_shardings=sh, out_shardings=lead(mesh, jax.eval_shape(fn, *args)),
                       donate_argnums=0).lower(*args).compile(
        compiler_options={"xla_cpu_use_fusion_emitters": emitters})
    med, best, out = timed(compiled, args, repeats)
    n = int(jnp.sum(out[1]))
    return {"updates": n, "median_s": med, "min_s": best}


def bare_updates(prog, emitters: bool, repeats: int, num_updates: int) -> dict:
    """``td3.update_many`` for one seed on one device: the plain TD3 loop."""
    import jax

    from asp_jax.agents import td3

    key = jax.random.PRNGKey(0)
    bob = jax.tree.map(jax.numpy.copy, td3.init(prog.bob_spec, key))  # targets alias the online params
    buf = filled_buffer(prog, key)
    rows = {k: buf.data[k] for k in ("obs", "action", "reward", "next_obs", "terminal")}
    rows["obs"] = jax.numpy.concatenate([rows["obs"], buf.data["goal"]], -1)
    rows["next_obs"] = jax.numpy.concatenate([rows["next_obs"], buf.data["goal"]], -1)
    flat = buf.replace(data=rows)
    fn = jax.jit(lambda b, bf, k: td3.update_many(prog.bob_spec, b, bf, k, num_updates), donate_argnums=0)
    compiled = fn.lower(bob, flat, key).compile(compiler_options={"xla_cpu_use_fusion_emitters": emitters})
    med, best, _ = timed(compiled, (bob, flat, key), repeats)
    return {"updates": num_updates, "median_s": med, "min_s": best}


def size_rows(a, hidden: int, batch: int, n_devices: int) -> list[dict]:
    """The rows of one (hidden, batch): the bare loop, then the program's loops per layout and emitters."""
    rows = []
    one = ur3e_program(hidden, batch, 1, a.quick)
    sp = one.bob_spec
    flops = update_flops(sp.obs_dim, sp.action_dim, hidden, sp.layers, batch, sp.policy_delay)
    peak = matmul_peak(a.repeats, hidden, batch, a.quick)

    def add(kind, loop, S, devices, emitters, r):
        ups = r["updates"] / r["median_s"]
        row = {"hidden": hidden, "batch": batch, "kind": kind, "loop": loop, "seeds": S, "devices": devices,
               "fusion_emitters": emitters, "updates_per_s": round(ups, 1),
               "updates_per_s_best": round(r["updates"] / r["min_s"], 1),
               "gflops": round(ups * flops / 1e9, 1), "mflop_per_update": round(flops / 1e6, 2),
               "peak_square_gflops": peak["square"]["gflops"], "peak_layer_gflops": peak["layer"]["gflops"],
               "load": load()}
        rows.append(row)
        print(json.dumps(row), flush=True)

    emitter_modes = (False,) if a.quick else (False, True)
    for emitters in emitter_modes:
        add("bare", "update_many", 1, 1, emitters, bare_updates(one, emitters, a.repeats, one.static_updates))
    S = 2 if a.quick else 5
    grid = [(S, min(S, n_devices))] if a.quick or not a.full_grid else [(1, 1), (S, 1), (S, min(S, n_devices))]
    for seeds, devices in grid:
        for traced in (False, True):
            prog = ur3e_program(hidden, batch, seeds, a.quick, traced=traced)
            for emitters in emitter_modes:
                add("program", "general" if traced else "block", seeds, devices, emitters,
                    program_updates(prog, devices, emitters, a.repeats))
    return rows


def part_updates(a, n_devices: int) -> list[dict]:
    sizes = QUICK_SIZES if a.quick else [tuple(int(x) for x in v.split("x")) for v in a.sizes.split(",")]
    return [row for hidden, batch in sizes for row in size_rows(a, hidden, batch, n_devices)]


# -- (b) one chunk split into parts ---------------------------------------------------------------


def chunk_time(cfg, devices: int, repeats: int) -> dict:
    import jax
    import numpy as np

    from asp_jax import train

    prog, mesh = train.build_sharded(cfg, devices)
    seeds = train.place(train.seed_array(cfg), mesh)
    state = train.init_state(prog, mesh, seeds)
    compiled, compile_s = train.compile_chunk(prog, state, seeds, mesh)
    state, out = compiled(state, seeds)  # the first chunk fills the buffer
    jax.block_until_ready(out)
    times, updates = [], 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        state, out = compiled(state, seeds)
        jax.block_until_ready(out)
        times.append(time.perf_counter() - t0)
        updates = int(np.sum(np.asarray(out["iter"]["td3_updates"])))
    mem = compiled.memory_analysis()
    mem = mem[0] if isinstance(mem, (list, tuple)) and mem else mem  # per device (they are alike)
    mib = lambda name: round(getattr(mem, name, 0) / 2**20, 1) if mem is not None else None
    return {"compile_s": round(compile_s, 1), "median_s": statistics.median(times), "min_s": min(times),
            "updates": updates, "state": state, "prog": prog, "mesh": mesh, "seeds": seeds,
            "memory_mib": {k: mib(f"{k}_size_in_bytes") for k in ("argument", "output", "alias", "temp")}}


def piece_time(fn, args, mesh, repeats: int, emitters: bool):
    import jax

    from asp_jax import sharding

    lead = sharding.leading_axis_sharding
    f = jax.jit(fn, in_shardings=lead(mesh, args), out_shardings=lead(mesh, jax.eval_shape(fn, *args)))
    compiled = f.lower(*args).compile(compiler_options={"xla_cpu_use_fusion_emitters": emitters})
    med, _, _ = timed(compiled, args, repeats, chain=False)
    return med


QUICK_PROFILE = ["train.num_envs=4", "train.eval_every=8", "td3.max_steps=20", "ppo.max_steps=15", "td3.hidden=32",
                 "ppo.hidden=32", "td3.buffer_size=4000", "td3.batch_size=16", "train.eval_goals=4",
                 "td3.train_freq=4", "train.seeds=2"]


def profile_config(a, path: str, n_devices: int) -> dict:
    import jax
    import jax.numpy as jnp

    from asp_jax import config as C
    from asp_jax import train
    from asp_jax.agents import ppo

    cfg = C.load(path, QUICK_PROFILE if a.quick else [])
    devices = min(cfg.train.seeds, n_devices)
    full = chunk_time(cfg, devices, a.repeats)
    no_upd = chunk_time(cfg.replace(**{"td3.train_freq": 0.0}), devices, a.repeats)
    prog, mesh, state, seeds = full["prog"], full["mesh"], full["state"], full["seeds"]
    emitters = train.compiler_options(cfg).get("xla_cpu_use_fusion_emitters", False)
    n_per_seed = full["updates"] // cfg.train.seeds

    def sampling(st, key):
        def body(i, acc):
            rows, _ = prog.sample_minibatch(st.buffer, st.teacher, jax.random.fold_in(key, i))
            return acc + jnp.sum(rows["reward"]) + jnp.sum(rows["obs"][:, 0])
        return jax.lax.fori_loop(0, n_per_seed, body, jnp.float32(0.0))

    keys = jax.vmap(jax.random.PRNGKey)(jnp.arange(cfg.train.seeds))
    t_sample = piece_time(jax.vmap(sampling), (state, keys), mesh, a.repeats, emitters)
    t_eval = piece_time(jax.vmap(lambda st, s: prog.evaluate(st, s, st.evaluations)), (state, seeds), mesh,
                        a.repeats, emitters)
    t_ppo = 0.0
    alice_spec = getattr(prog.teacher, "alice_spec", None)  # ASP's
    if alice_spec is not None:
        B, T = prog.num_envs, cfg.ppo.max_steps
        od, ad = alice_spec.obs_dim, alice_spec.action_dim

        def ppo_chunk(st, key):
            """Alice's updates of one chunk (one per iteration) on a batch of an iteration's shape."""
            alice = jax.tree.map(lambda x: x[0], st.teacher.alices)
            z = jnp.zeros((B, T), jnp.float32)
            batch = ppo.Rollout(obs=jax.random.normal(key, (B, T, od)), action=jnp.zeros((B, T, ad)),
                                log_prob=z, value=z, reward=z.at[:, -1].set(1.0),
                                terminal=jnp.zeros((B, T), bool).at[:, -1].set(True),
                                mask=jnp.ones((B, T), bool), bootstrap_value=z)
            return jax.lax.fori_loop(
                0, prog.iterations_per_chunk,
                lambda i, al: ppo.update(alice_spec, al, batch, jax.random.fold_in(key, i))[0], alice)

        t_ppo = piece_time(jax.vmap(ppo_chunk), (state, keys), mesh, a.repeats, emitters)
    t_full, t_no = full["median_s"], no_upd["median_s"]
    row = {"config": path, "seeds": cfg.train.seeds, "devices": devices, "episodes_per_chunk": cfg.train.eval_every,
           "chunk_s": round(t_full, 2), "chunk_s_best": round(full["min_s"], 2),
           "chunk_without_bob_updates_s": round(t_no, 2),
           "bob_updates_s": round(t_full - t_no - t_sample, 2), "sampling_s": round(t_sample, 2),
           "alice_ppo_s": round(t_ppo, 2), "evaluation_s": round(t_eval, 2),
           "rollouts_and_replay_writes_s": round(t_no - t_ppo - t_eval, 2),
           "bob_updates": full["updates"], "program_updates_per_s": round(full["updates"] / t_full, 1),
           "compile_s": full["compile_s"], "fusion_emitters": emitters, "memory_mib": full["memory_mib"],
           "load": load()}
    print(json.dumps(row), flush=True)
    return row


def update_cost(spec) -> float:
    """XLA's FLOP count of one update (a ``td3.update_block`` of ``policy_delay`` updates, one seed, / delay)."""
    import jax
    import jax.numpy as jnp

    from asp_jax.agents import td3

    B, n = spec.batch_size, spec.policy_delay
    batch = td3.Transition(obs=jnp.ones((B, spec.obs_dim)), action=jnp.zeros((B, spec.action_dim)),
                           reward=jnp.zeros(B), next_obs=jnp.ones((B, spec.obs_dim)), terminal=jnp.zeros(B, bool))
    state = td3.init(spec, jax.random.PRNGKey(0))
    fn = jax.jit(lambda st, bs, ks: td3.update_block(spec, st, bs, ks))
    cost = fn.lower(state, [batch] * n, list(jax.random.split(jax.random.PRNGKey(1), n))).compile().cost_analysis()
    cost = cost[0] if isinstance(cost, list) else cost
    return float(cost["flops"]) / n


def part_options(a, n_devices: int) -> list[dict]:
    from asp_jax import config as C
    from asp_jax.apps.sweep import load_trial_list
    from asp_jax.program import Program

    trials = load_trial_list(Path(a.space))
    peak = None
    rows = []
    for i, values in enumerate(trials[:1] if a.quick else trials):
        over = {"train.seeds": 2 if a.quick else 5, "td3.buffer_size": 20_000 if a.quick else 200_000, **values}
        if a.quick:
            over |= {"td3.hidden": 32, "td3.batch_size": 16}
        prog = Program.build(C.load(a.base, over))
        sp = prog.bob_spec
        if peak is None:
            peak = matmul_peak(a.repeats, sp.hidden, sp.batch_size, a.quick)
        flops = update_cost(sp)
        r = program_updates(prog, min(prog.cfg.train.seeds, n_devices), False, a.repeats)
        ups = r["updates"] / r["median_s"]
        row = {"trial": i, "options": values, "updates_per_s": round(ups, 1),
               "updates_per_episode": prog.cfg.td3.train_freq, "batch": sp.batch_size,
               "mflop_per_update": round(flops / 1e6, 3), "gflops": round(ups * flops / 1e9, 1),
               "peak_square_gflops": peak["square"]["gflops"], "peak_layer_gflops": peak["layer"]["gflops"],
               "load": load()}
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def part_profile(a, n_devices: int) -> list[dict]:
    return [profile_config(a, path, n_devices) for path in a.configs.split(",")]


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--part", choices=("updates", "profile", "options", "all"), default="all")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--sizes", default=",".join(f"{h}x{b}" for h, b in SIZES), help="HIDDENxBATCH,... (--part updates)")
    p.add_argument("--full-grid", action="store_true", help="also 1 seed and 5 seeds on 1 device (--part updates)")
    p.add_argument("--configs", default="configs/ur3e_sparse_her.yaml,configs/ur3e_sparse_asp.yaml",
                   help="configs to profile (--part profile)")
    p.add_argument("--space", default="configs/sweeps/ur3e_parallel.yaml", help="trials of --part options")
    p.add_argument("--base", default="configs/ur3e_sparse_her_fast.yaml", help="the config --part options varies")
    p.add_argument("--devices", type=int, default=5, help="host devices (the program's one-per-seed layout)")
    p.add_argument("--json", help="write the rows to this file")
    p.add_argument("--quick", action="store_true", help="tiny sizes, 2 seeds, 1 repeat: a smoke run")
    a = p.parse_args(argv)
    if a.quick:
        a.repeats, a.devices = 1, 2
    from asp_jax import sharding

    sharding.set_host_devices(a.devices)  # before jax starts its CPU backend
    import jax

    out = {"argv": sys.argv[1:], "devices": [str(d) for d in jax.devices()], "cpu_count": os.cpu_count()}
    if a.part in ("updates", "all"):
        out["updates"] = part_updates(a, a.devices)
    if a.part in ("profile", "all"):
        out["profile"] = part_profile(a, a.devices)
    if a.part in ("options", "all"):
        out["options"] = part_options(a, a.devices)
    if a.json:
        from asp_jax.files import atomic_write_json

        atomic_write_json(a.json, out)


if __name__ == "__main__":
    main()

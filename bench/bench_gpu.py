"""Issue 19 on one accelerator: every measurement in one command that stops by itself and writes one JSON.

    python bench/bench_gpu.py [--quick] [--json PATH] [--parts a_env,b_program,...] [--fast-config PATH]
    bash bench/gpu.sh [same options]    # on the GPU machine: installs the carried wheels first (see its header)

Parts (each runs in its own process with its own time budget; a part that fails, hangs or runs out of time
loses only itself; each part's record says ``status``, ``wall_s``, ``budget_s`` and ``hit_budget``):

a_env          UR3e env steps/s of ``vmap(env.step)`` under ``lax.scan`` (``bench_env.bench_mjx``, AOT,
               compile apart) for B = 1k, 4k, 16k, 64k with ``env.physics`` fast, chain and mjx; MJX's Warp
               backend (raw ``mjx.step``, ``put_model(..., impl="warp")``) only if ``warp`` imports; against
               the same machine's MuJoCo C ``mujoco.rollout`` on all cores (``bench_env.bench_c``) in a
               separate process that never starts JAX.
b_program      the training program (``train.build_sharded`` / ``init_state`` / ``compile_chunk``) of
               configs/ur3e_sparse_her.yaml with 5 and with 100 seeds in one program: compile, one warm-up
               chunk, then timed chunks (steady state); episodes/s, env steps/s, the full run's projected
               wall time (init + compile + chunks x median chunk) and the 100-seed / 5-seed chunk cost.
c_sweep        ``asp_jax.apps.sweep.run`` (what ``asp-jax sweep`` calls) with 32 trials of the traced space: one
               vmapped program; two evaluations' worth of episodes; wall time, compile, trial-episodes/s.
d_fast         the fast UR3e HER config (``--fast-config``, default configs/ur3e_sparse_her_fast.yaml) with 5
               seeds until the mean eval success over seeds reaches 0.8: wall-clock from building the
               program (compile included) to that evaluation. Skipped with a note when the file is missing
               (``--quick`` always runs the loop on the quick config instead, marked ``stand_in``).
e_correctness  a tiny UR3e HER run (a few chunks) on the default backend and the same run on the CPU
               (``JAX_PLATFORMS=cpu`` in a subprocess, concurrently): per chunk and overall max |difference| of
               the eval curves (success, final distance, time to goal) and the critic loss; for matmul
               precision ``highest`` and the backend's default.

``--quick``: tiny sizes (B = 4, a 1-D point-mass HER config for the training parts), every part, on whatever
backend is present; tests/test_bench_gpu.py runs it on the CPU. Budgets and the arithmetic: bench/GPU.md.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import traceback

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = os.path.join(ROOT, "bench")
for _p in (BENCH, ROOT):
    if _p not in sys.path:
        sys.path.insert(0, _p)

PARTS = ("a_env", "b_program", "c_sweep", "d_fast", "e_correctness")
# Seconds per part on the GPU (sum 450 s, + ~20 s for gpu.sh's wheels and checks: <= 8 min; bench/GPU.md).
BUDGETS = {"a_env": 120, "b_program": 140, "c_sweep": 40, "d_fast": 60, "e_correctness": 90}
QUICK_BUDGETS = {p: 900 for p in PARTS}  # hang guards only: --quick takes seconds to minutes per part (load)
GRACE_S = 10  # a part's process is killed this long after its budget (it stops itself before)
PACKAGES = ["jax", "jaxlib", "jax-cuda13-plugin", "jax-cuda12-plugin", "mujoco", "mujoco-mjx", "brax", "flax",
            "optax", "chex", "orbax-checkpoint", "numpy", "warp-lang"]

FULL = {
    "env_batches": (1024, 4096, 16384, 65536), "env_steps": 10, "env_min_time": 0.5,
    "program_config": "configs/ur3e_sparse_her.yaml", "program_seeds": (5, 100), "program_chunks": 3,
    "sweep_trials": 32, "sweep_buffer": 100_000,
    "fast_seeds": 5,
    "check_config": "configs/ur3e_sparse_her.yaml", "check_chunks": 3, "check_precisions": ("highest", "default"),
}
# ur3e_sparse_her shrunk so that part e compiles and runs in seconds on the GPU and the CPU
CHECK_OVERRIDES = ["td3.hidden=32", "td3.max_steps=20", "td3.batch_size=32", "td3.buffer_size=5000",
                   "td3.train_freq=2", "train.num_envs=8", "train.eval_every=8", "train.eval_goals=8",
                   "train.seeds=2", "train.episodes=24"]
# --quick: the 1-D point mass with HER, sizes of tests/_tiny.py. Parts b (2 seeds), d (stand-in) and e run
# one program, parts b (4 seeds) and c (4 trials) another, so with a compilation cache (a fresh temporary
# one unless JAX_COMPILATION_CACHE_DIR or --cache names one) --quick compiles each once.
QUICK_CONFIG = {
    "name": "bench_gpu_quick",
    "env": {"name": "pointmass", "dim": 1},
    "td3": {"hidden": 16, "max_steps": 10, "batch_size": 16, "buffer_size": 500, "train_freq": 2,
            "train_freq_unit": "episode", "expl_noise": 0.2},
    "curriculum": {"name": "her", "her": {"strategy": "future", "k": 4}},
    "train": {"episodes": 16, "num_envs": 4, "eval_every": 8, "eval_goals": 5, "seeds": 2},
}
QUICK = {
    "env_batches": (4,), "env_steps": 2, "env_min_time": 0.2,
    "program_config": QUICK_CONFIG, "program_seeds": (2, 4), "program_chunks": 1,
    "sweep_trials": 4, "sweep_buffer": 500,
    "fast_seeds": 2,
    "check_config": QUICK_CONFIG, "check_chunks": 2, "check_precisions": ("default",),
}


# -- small helpers ------------------------------------------------------------------------------------
def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def _write_json(path: str, obj) -> None:
    """Atomic (a reader, or a kill, never sees half a file) and strict JSON: NaN and inf are written as null."""
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        json.dump(_clean(obj), f, indent=1, default=_json_default, allow_nan=False)
    os.replace(tmp, path)


def _clean(x):
    if type(x).__module__ == "numpy" and hasattr(x, "tolist"):  # arrays and numpy scalars
        x = x.tolist()
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    return x


def _json_default(x):
    try:
        import numpy as np

        if isinstance(x, np.ndarray):
            return x.tolist()
        if isinstance(x, np.generic):
            return x.item()
    except ImportError:  # pragma: no cover
        pass
    return str(x)


def _num(x) -> float | None:
    """JSON-safe float: NaN and inf become None (and are reported as such)."""
    x = float(x)
    return x if math.isfinite(x) else None


def _load_cfg(spec, overrides=()):
    from asp_jax import config as C

    if isinstance(spec, dict):
        return C.from_dict(C.apply_overrides(spec, list(overrides)), source="<bench_gpu>")
    return C.load(os.path.join(ROOT, spec) if not os.path.isabs(spec) else spec, list(overrides))


def _cfg_label(spec) -> str:
    return spec if isinstance(spec, str) else f"<quick: {spec['env']['name']} {spec['curriculum']['name']}>"


def _backend() -> dict:
    import jax

    from asp_jax import _runtime

    d = jax.devices()[0]
    return {"backend": jax.default_backend(), "device_kind": d.device_kind, "devices": len(jax.devices()),
            "xla_flags": os.environ.get("XLA_FLAGS", ""),
            "cpu_fusion_emitters_disabled": _runtime.fusion_emitters_disabled()}


class Part:
    """What a part's process records: results so far (rewritten after every measurement), its deadline."""

    def __init__(self, path: str, budget: float):
        self.path, self.t0, self.budget = path, time.perf_counter(), budget
        self.rec = {"result": {}, "hit_budget": False, "notes": []}

    def left(self) -> float:
        return self.budget - (time.perf_counter() - self.t0)

    def save(self) -> None:
        _write_json(self.path, self.rec)

    def set(self, key, value) -> None:
        self.rec["result"][key] = value
        self.save()

    def out_of_budget(self, need: float, what: str) -> bool:
        """True (and noted) if ``need`` seconds are not left for ``what``."""
        if self.left() >= need:
            return False
        self.rec["hit_budget"] = True
        self.rec["notes"].append(f"skipped {what}: needs ~{need:.0f} s, {max(self.left(), 0):.0f} s of the "
                                 f"budget left")
        self.save()
        return True


def _err(e: BaseException) -> dict:
    return {"error": f"{type(e).__name__}: {e}"[:2000], "traceback_tail": traceback.format_exc()[-1500:]}


# -- part a: env throughput ---------------------------------------------------------------------------
def c_worker(batches, steps: int, min_time: float, threads: int, out: str) -> None:
    """MuJoCo C ``mujoco.rollout`` (bench_env.bench_c): this process imports jax but never starts it."""
    import bench_env  # imports jax but starts no backend

    from asp_jax.envs.ur3e import load_mj_model, task

    mj = load_mj_model()
    rows = []
    for B in batches:
        try:
            r = bench_env.bench_c(mj, B, steps, min_time, threads)
            rows.append({"B": B, **r, "env_steps_per_s": r["physics_steps_per_s"] / task.N_FRAMES})
        except Exception as e:  # noqa: BLE001
            rows.append({"B": B, **_err(e)})
        _write_json(out, rows)
        print(f"C rollout B={B}: {rows[-1].get('env_steps_per_s', rows[-1].get('error'))}", flush=True)


def bench_warp(B: int, nstep: int, min_time: float) -> dict:
    """Raw ``mjx.step`` of the UR3e model with ``impl="warp"`` (``vmap`` over B data, ``nstep`` physics
    steps per call under ``lax.scan``). Not run in this repository's CI: warp-lang is not installed there."""
    import jax
    import jax.numpy as jnp
    from mujoco import mjx

    from asp_jax.envs.ur3e import load_mj_model

    mj = load_mj_model()
    m = mjx.put_model(mj, impl="warp")
    d0 = mjx.make_data(mj, impl="warp")
    q = jax.random.uniform(jax.random.PRNGKey(0), (B, mj.nq), minval=-1.0, maxval=1.0) * 0.5
    data = jax.vmap(lambda qq: d0.replace(qpos=qq))(q)

    def run(d):
        def body(d, _):
            return jax.vmap(mjx.step, in_axes=(None, 0))(m, d), None

        return jax.lax.scan(body, d, None, length=nstep)[0]

    t0 = time.perf_counter()
    compiled = jax.jit(run).lower(data).compile()
    compile_s = time.perf_counter() - t0
    data = compiled(data)
    jax.block_until_ready(data.qpos)
    calls, t0 = 0, time.perf_counter()
    while True:
        data = compiled(data)
        jax.block_until_ready(data.qpos)
        calls += 1
        elapsed = time.perf_counter() - t0
        if elapsed >= min_time:
            break
    if not bool(jnp.all(jnp.isfinite(data.qpos))):
        raise RuntimeError("Warp benchmark produced non-finite qpos")
    from asp_jax.envs.ur3e import task

    phys = calls * B * nstep / elapsed
    return {"B": B, "compile_s": compile_s, "physics_steps_per_s": phys, "env_steps_per_s": phys / task.N_FRAMES,
            "note": "raw mjx.step only (no env logic); env steps = physics steps / N_FRAMES"}


def part_a(sz: dict, part: Part, args) -> None:
    batches, T, mt = sz["env_batches"], sz["env_steps"], sz["env_min_time"]
    threads = args.threads or os.cpu_count()
    # 1. MuJoCo C first, in its own process (B = 4096 once hung in bench_env.py when C ran after JAX had
    # started in the same process), while this process has not started JAX either.
    c_budget = min(40.0, 0.3 * part.budget)
    c_out = part.path + ".c.json"
    cmd = [sys.executable, os.path.abspath(__file__), "--c-worker", "--batches", ",".join(map(str, batches)),
           "--steps", str(T), "--min-time", str(mt), "--threads", str(threads), "--part-out", c_out]
    env = dict(os.environ, JAX_PLATFORMS="cpu")
    t0 = time.perf_counter()
    try:
        rc = _run_group(cmd, env, c_budget)
        c_status = "ok" if rc == 0 else f"exit {rc}"
    except subprocess.TimeoutExpired:
        c_status = f"killed at its {c_budget:.0f} s budget"
        part.rec["hit_budget"] = True
    c_rows = json.load(open(c_out)) if os.path.exists(c_out) else []
    part.set("c_rollout", {"status": c_status, "wall_s": round(time.perf_counter() - t0, 1), "threads": threads,
                           "steps_per_call": T, "rows": c_rows})

    # 2. JAX: every physics (fast, mjx, chain). Largest B first: if the budget runs out, the small ones go.
    import bench_env
    import jax

    from asp_jax.envs.ur3e import PHYSICS, UR3e

    part.set("backend", _backend())
    envs = {ph: UR3e(reward="dense", init="random", physics=ph) for ph in PHYSICS}
    rows, cost = [], 0.0
    order = [(B, ph) for B in sorted(batches, reverse=True) for ph in PHYSICS]
    for B, ph in order:
        if part.out_of_budget(cost * 1.1 + 2 * mt, f"B={B} physics={ph}"):
            continue
        t0 = time.perf_counter()
        try:
            r = bench_env.bench_mjx(envs[ph], B, T, mt, None)
            rows.append({"B": B, "physics": ph, **r})
        except Exception as e:  # noqa: BLE001
            rows.append({"B": B, "physics": ph, **_err(e)})
        cost = max(cost, time.perf_counter() - t0)
        rows.sort(key=lambda r: (r["B"], r["physics"]))
        part.set("jax_rows", rows)
        print(f"env B={B} {ph}: {rows[-1].get('env_steps_per_s', rows[-1].get('error'))}", flush=True)
        jax.clear_caches()
    c_by_b = {r["B"]: r.get("env_steps_per_s") for r in c_rows}
    summary = {}
    for r in rows:
        if "env_steps_per_s" in r and c_by_b.get(r["B"]):
            r["vs_c"] = r["env_steps_per_s"] / c_by_b[r["B"]]
    for ph in PHYSICS:
        ok = [r for r in rows if r["physics"] == ph and "env_steps_per_s" in r]
        if ok:
            best = max(ok, key=lambda r: r["env_steps_per_s"])
            summary[ph] = {"best_env_steps_per_s": best["env_steps_per_s"], "at_B": best["B"]}
    faster = {}
    for B in batches:
        pair = {r["physics"]: r["env_steps_per_s"] for r in rows if r["B"] == B and "env_steps_per_s" in r}
        if len(pair) == 2:
            faster[str(B)] = max(pair, key=pair.get)
    c_ok = [r["env_steps_per_s"] for r in c_rows if "env_steps_per_s" in r]
    summary["c_best_env_steps_per_s"] = max(c_ok) if c_ok else None
    summary["faster_physics_by_B"] = faster
    part.set("jax_rows", rows)
    part.set("summary", summary)

    # 3. Warp, only where it imports.
    try:
        import warp  # noqa: F401
    except Exception as e:  # noqa: BLE001
        part.set("warp", {"skipped": f"warp not importable ({type(e).__name__}: {e}); warp-lang==1.18.0 "
                                     "(mujoco-mjx[warp]) is a 142 MiB wheel, over the 64 MiB that can be carried"})
        return
    wrows = []
    for B in sorted(batches, reverse=True)[:2]:
        if part.out_of_budget(max(cost, 10.0), f"warp B={B}"):
            break
        try:
            wrows.append(bench_warp(B, T * 10, mt))
        except Exception as e:  # noqa: BLE001
            wrows.append({"B": B, **_err(e)})
        part.set("warp", {"rows": wrows})


# -- part b: the training program's episodes/s --------------------------------------------------------
def time_program(cfg, chunks: int, part: Part | None = None, label: str = "") -> dict:
    """Build, init, AOT-compile, one warm-up chunk, then up to ``chunks`` timed chunks (each with the
    host fetch of its outputs, as the trainer's loop does)."""
    import jax
    import numpy as np

    from asp_jax import replay, train
    from asp_jax.program import bob_example

    t0 = time.perf_counter()
    prog, mesh = train.build_sharded(cfg, 1)
    seeds = train.place(train.seed_array(cfg), mesh)
    state = train.init_state(prog, mesh, seeds)
    jax.block_until_ready(state)
    init_s = time.perf_counter() - t0
    compiled, compile_s = train.compile_chunk(prog, state, seeds, mesh)
    t1 = time.perf_counter()
    state, out = compiled(state, seeds)
    out = jax.device_get(out)
    first_s = time.perf_counter() - t1
    eps, steps = float(np.sum(out["episodes"])), float(np.sum(out["env_steps"]) + np.sum(out["teacher_env_steps"]))
    times, d_eps, d_steps = [], 0.0, 0.0
    for _ in range(chunks):
        if part is not None and part.out_of_budget(1.3 * (times[-1] if times else first_s), f"{label} chunk"):
            break
        t1 = time.perf_counter()
        state, out = compiled(state, seeds)
        out = jax.device_get(out)
        times.append(time.perf_counter() - t1)
        e2, s2 = float(np.sum(out["episodes"])), float(np.sum(out["env_steps"]) + np.sum(out["teacher_env_steps"]))
        d_eps, d_steps, eps, steps = d_eps + e2 - eps, d_steps + s2 - steps, e2, s2
    r = {"seeds": cfg.train.seeds, "num_envs": cfg.train.num_envs, "eval_every": cfg.train.eval_every,
         "episodes_per_seed_full_run": cfg.train.episodes, "num_chunks_full_run": prog.num_chunks,
         "replay_gib": replay.memory_bytes(cfg.td3.buffer_size, bob_example(prog.env), cfg.train.seeds) / 2**30,
         "init_s": init_s, "compile_s": compile_s, "first_chunk_s": first_s, "chunk_s": times}
    if times:
        med = float(np.median(times))
        total = sum(times)
        r |= {"chunk_s_median": med, "episodes_per_s": d_eps / total, "env_steps_per_s": d_steps / total,
              "projected_full_run_s": init_s + compile_s + prog.num_chunks * med}
    del state, compiled
    return r


def part_b(sz: dict, part: Part, args) -> None:
    part.set("backend", _backend())
    part.set("config", _cfg_label(sz["program_config"]))
    rows = []
    for S in sz["program_seeds"]:
        if rows and "compile_s" in rows[-1]:
            last = rows[-1]
            need = last["init_s"] + last["compile_s"] + 2 * last.get("chunk_s_median", last["first_chunk_s"])
            if part.out_of_budget(need, f"seeds={S}"):
                rows.append({"seeds": S, "skipped": part.rec["notes"][-1]})
                part.set("rows", rows)
                continue
        try:
            rows.append(time_program(_load_cfg(sz["program_config"], [f"train.seeds={S}"]),
                                     sz["program_chunks"], part, f"seeds={S}"))
        except Exception as e:  # noqa: BLE001
            rows.append({"seeds": S, **_err(e)})
        part.set("rows", rows)
        print(f"program seeds={S}: {rows[-1].get('episodes_per_s', rows[-1].get('error'))} episodes/s", flush=True)
        import jax

        jax.clear_caches()
    ok = [r for r in rows if "chunk_s_median" in r]
    if len(ok) == 2:
        part.set("cost_ratio", {"seeds": [ok[0]["seeds"], ok[1]["seeds"]],
                                "chunk_cost_ratio": ok[1]["chunk_s_median"] / ok[0]["chunk_s_median"]})


# -- part c: the sweep as one vmapped program ---------------------------------------------------------
def part_c(sz: dict, part: Part, args) -> None:
    from asp_jax.apps import sweep

    part.set("backend", _backend())
    base = _load_cfg(sz["program_config"])
    over = [f"train.episodes={2 * base.train.eval_every}", "train.checkpoint_every=0",
            f"td3.buffer_size={sz['sweep_buffer']}"]
    cfg = _load_cfg(sz["program_config"], over)
    trials = sz["sweep_trials"]
    part.set("setup", {"config": _cfg_label(sz["program_config"]), "overrides": over, "trials": trials,
                       "space": "traced"})
    out = tempfile.mkdtemp(prefix="bench_gpu_sweep_")
    try:
        t0 = time.perf_counter()
        s = sweep.run(cfg, out, trials=trials, space_name="traced", progress=False)
        wall = time.perf_counter() - t0
        with open(os.path.join(out, "group_0", "summary.json")) as f:
            g = json.load(f)
        eps = trials * cfg.train.episodes
        part.set("run", {"programs": len(s["groups"]), "wall_s": wall, "compile_s": g["compile_seconds"],
                         "run_s": g["run_seconds"], "trial_episodes": eps,
                         "trial_episodes_per_s": eps / max(g["run_seconds"], 1e-9),
                         "env_steps_per_s": g["env_steps_per_second"],
                         "best_trial": s["best"]["trial"], "best_rank_score": s["best"]["rank_score"]})
    finally:
        shutil.rmtree(out, ignore_errors=True)


# -- part d: the fast config to 0.8 -------------------------------------------------------------------
def part_d(sz: dict, part: Part, args) -> None:
    path = args.fast_config
    full = path if os.path.isabs(path) else os.path.join(ROOT, path)
    spec = path
    if args.quick:  # tiny sizes always: the real fast config would take minutes on a CPU
        spec = sz["program_config"]
        part.set("stand_in", f"--quick: the loop ran on the quick config, not {path} "
                             f"({'present' if os.path.exists(full) else 'missing'})")
    elif not os.path.exists(full):
        part.rec["skipped"] = (f"{path} does not exist (another issue creates the fast UR3e HER config); "
                               "nothing measured")
        part.save()
        return
    import jax
    import numpy as np

    from asp_jax import train

    part.set("backend", _backend())
    cfg = _load_cfg(spec, [f"train.seeds={sz['fast_seeds']}"])
    thr = args.fast_threshold
    t0 = time.perf_counter()
    prog, mesh = train.build_sharded(cfg, 1)
    seeds = train.place(train.seed_array(cfg), mesh)
    state = train.init_state(prog, mesh, seeds)
    compiled, compile_s = train.compile_chunk(prog, state, seeds, mesh)
    res = {"config": _cfg_label(spec), "seeds": cfg.train.seeds, "threshold": thr, "compile_s": compile_s,
           "reached": False, "time_to_threshold_s": None, "episodes_to_threshold": None, "curve": []}
    last = 0.0
    for c in range(prog.num_chunks):
        if c and part.out_of_budget(1.3 * last, f"chunk {c + 1} of {prog.num_chunks}"):
            break
        t1 = time.perf_counter()
        state, out = compiled(state, seeds)
        ev = np.asarray(jax.device_get(out["eval"]["success"]), np.float64)
        last = time.perf_counter() - t1
        wall = time.perf_counter() - t0
        res["curve"].append({"episode": int(np.asarray(out["episodes"])[0]), "wall_s": wall,
                             "eval_success_mean": float(ev.mean()), "eval_success_std": float(ev.std())})
        if ev.mean() >= thr:
            res |= {"reached": True, "time_to_threshold_s": wall, "episodes_to_threshold": res["curve"][-1]["episode"]}
            break
        part.set("run", res)
    res["wall_s"] = time.perf_counter() - t0
    part.set("run", res)


# -- part e: same curves on the accelerator and on the CPU --------------------------------------------
def curves(spec, overrides, chunks: int, precision: str) -> dict:
    """The eval curves (and critic loss) of ``chunks`` chunks on the default backend."""
    import contextlib

    import jax
    import numpy as np

    from asp_jax import train

    cfg = _load_cfg(spec, overrides)
    ctx = contextlib.nullcontext() if precision == "default" else jax.default_matmul_precision(precision)
    out_c = {k: [] for k in ("eval_success", "eval_final_distance", "eval_time_to_goal", "td3_critic_loss")}
    with ctx:
        prog, mesh = train.build_sharded(cfg, 1)
        seeds = train.place(train.seed_array(cfg), mesh)
        state = train.init_state(prog, mesh, seeds)
        compiled, compile_s = train.compile_chunk(prog, state, seeds, mesh)
    for _ in range(chunks):
        state, out = compiled(state, seeds)
        out = jax.device_get(out)
        out_c["eval_success"].append(np.asarray(out["eval"]["success"], np.float64).tolist())
        out_c["eval_final_distance"].append(np.asarray(out["eval"]["final_distance"], np.float64).tolist())
        out_c["eval_time_to_goal"].append(np.asarray(out["eval"]["time_to_goal"], np.float64).tolist())
        loss = np.asarray(out["iter"]["td3_critic_loss"], np.float64).reshape(cfg.train.seeds, -1)
        out_c["td3_critic_loss"].append(np.nanmean(loss, axis=1).tolist() if np.isfinite(loss).any()
                                        else [math.nan] * cfg.train.seeds)
    return {"backend": jax.default_backend(), "compile_s": compile_s, "curves": out_c}


def _diff(a, b) -> dict:
    import numpy as np

    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)  # [chunks, seeds]
    both_nan = np.isnan(a) & np.isnan(b)
    d = np.where(both_nan, 0.0, np.abs(a - b))
    d = np.where(np.isnan(d), np.inf, d)  # NaN on one side only
    per_chunk = d.max(axis=1)
    return {"max_abs": _num(d.max()), "per_chunk": [_num(x) for x in per_chunk]}


def part_e(sz: dict, part: Part, args) -> None:
    spec = sz["check_config"]
    over = CHECK_OVERRIDES if isinstance(spec, str) else []
    part.set("setup", {"config": _cfg_label(spec), "overrides": over, "chunks": sz["check_chunks"]})
    part.set("backend", _backend())
    spec_file = part.path + ".spec.json"
    _write_json(spec_file, {"spec": spec, "overrides": over})
    runs = {}
    cost = 0.0
    for prec in sz["check_precisions"]:
        if runs and part.out_of_budget(cost * 1.1, f"precision {prec}"):
            break
        t0 = time.perf_counter()
        cpu_out = f"{part.path}.cpu_{prec}.json"
        cmd = [sys.executable, os.path.abspath(__file__), "--curves-worker", spec_file, "--chunks",
               str(sz["check_chunks"]), "--precision", prec, "--part-out", cpu_out]
        # the CPU reference runs beside this process's accelerator run (its compile is CPU work too)
        proc = subprocess.Popen(cmd, env=dict(os.environ, JAX_PLATFORMS="cpu"), start_new_session=True)
        r = {"precision": prec}
        try:
            acc = curves(spec, over, sz["check_chunks"], prec)
            r["accelerator"] = {"backend": acc["backend"], "compile_s": acc["compile_s"]}
            proc.wait(timeout=max(part.left() - 3, 1))
            with open(cpu_out) as f:
                cpu = json.load(f)
            r["cpu"] = {"backend": cpu["backend"], "compile_s": cpu["compile_s"]}
            r["max_abs_diff"] = {k: _diff(acc["curves"][k], cpu["curves"][k]) for k in acc["curves"]}
            r["curves_accelerator"], r["curves_cpu"] = acc["curves"], cpu["curves"]
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            part.rec["hit_budget"] = True
            r["error"] = "the CPU reference did not finish within the budget"
        except Exception as e:  # noqa: BLE001
            r |= _err(e)
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
        cost = max(cost, time.perf_counter() - t0)
        runs[prec] = r
        part.set("runs", runs)
        print(f"correctness ({prec}): {json.dumps(r.get('max_abs_diff', r.get('error')))[:400]}", flush=True)


PART_FNS = {"a_env": part_a, "b_program": part_b, "c_sweep": part_c, "d_fast": part_d, "e_correctness": part_e}


# -- the orchestrator ---------------------------------------------------------------------------------
def _versions() -> dict:
    from importlib import metadata

    out = {}
    for p in PACKAGES:
        try:
            out[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            out[p] = None
    return out


def _nvidia_smi() -> dict:
    exe = shutil.which("nvidia-smi")
    if not exe:
        return {"error": "nvidia-smi not found"}
    try:
        q = subprocess.run([exe, "--query-gpu=name,driver_version,memory.total,compute_cap", "--format=csv,noheader"],
                           capture_output=True, text=True, timeout=30)
        gpus = [dict(zip(("name", "driver", "memory_total", "compute_cap"), [x.strip() for x in line.split(",")]))
                for line in q.stdout.strip().splitlines()]
        head = subprocess.run([exe], capture_output=True, text=True, timeout=30).stdout
        cuda = next((ln.split("CUDA Version:")[1].strip(" |") for ln in head.splitlines() if "CUDA Version" in ln),
                    None)
        return {"gpus": gpus, "cuda_version": cuda, "returncode": q.returncode}
    except Exception as e:  # noqa: BLE001
        return {"error": f"{type(e).__name__}: {e}"}


def _targets(parts: dict, quick: bool = False) -> dict:
    """Issue 19's targets on one H100-class GPU, read off the results (None where not measured)."""
    def get(*path):
        x = parts
        for k in path:
            if not isinstance(x, dict) or k not in x:
                return None
            x = x[k]
        return x

    t = {"note": "--quick: tiny sizes, not issue 19's; 'met' is left out"} if quick else {}
    summ = get("a_env", "result", "summary") or {}
    best = max([v["best_env_steps_per_s"] for k, v in summ.items() if isinstance(v, dict)
                and "best_env_steps_per_s" in v] or [None], key=lambda v: -1 if v is None else v)
    t["env_steps_per_s_ge_1e6"] = {"value": best, "met": None if best is None else best >= 1e6}
    rows = get("b_program", "result", "rows") or []
    five = next((r for r in rows if r.get("seeds") == 5 and "projected_full_run_s" in r), None)
    v = five["projected_full_run_s"] if five else None
    t["full_config_5_seeds_le_600_s"] = {"value": v, "met": None if v is None else v <= 600,
                                         "how": "projected: init + compile + 100 chunks x median chunk"}
    ratio = get("b_program", "result", "cost_ratio")
    v = ratio["chunk_cost_ratio"] if ratio and ratio["seeds"] == [5, 100] else None
    t["seeds_100_le_10x_seeds_5"] = {"value": v, "met": None if v is None else v <= 10}
    run = get("d_fast", "result", "run")
    stand_in = get("d_fast", "result", "stand_in")
    v = run["time_to_threshold_s"] if run and not stand_in else None
    t["fast_config_to_0.8_le_60_s"] = {"value": v, "met": None if not run or stand_in else (v is not None and v <= 60)}
    if quick:
        for v in t.values():
            if isinstance(v, dict):
                v["met"] = None
    return t


NO_EMITTER_OPTION = "BENCH_GPU_NO_EMITTER_OPTION"


def _emitter_option_known(env: dict) -> bool:
    """Whether this jaxlib knows XLA's ``xla_cpu_use_fusion_emitters``. asp_jax sets it in XLA_FLAGS
    (``_runtime.py``) and per CPU program (``train.compiler_options``); jaxlib 0.11.2, the GPU image's, no
    longer has it: XLA aborts at start ("Unknown flag in XLA_FLAGS") and a CPU compile fails ("No such compile
    option"). Probed in a subprocess, since the abort kills the process."""
    flags = (env.get("XLA_FLAGS", "") + " --xla_cpu_use_fusion_emitters=false").strip()
    try:
        r = subprocess.run([sys.executable, "-c", "import jax; jax.devices()"], capture_output=True, timeout=120,
                           env=dict(env, JAX_PLATFORMS="cpu", XLA_FLAGS=flags))
        return r.returncode == 0
    except subprocess.TimeoutExpired:
        return True


def run_part(name: str, budget: float, args, tmp: str, env: dict) -> dict:
    path = os.path.join(tmp, f"{name}.json")
    cmd = [sys.executable, os.path.abspath(__file__), "--run-part", name, "--part-out", path, "--budget", str(budget),
           "--fast-config", args.fast_config, "--fast-threshold", str(args.fast_threshold)]
    cmd += ["--quick"] if args.quick else []
    cmd += ["--threads", str(args.threads)] if args.threads else []
    t0 = time.perf_counter()
    status = None
    print(f"== {name} (budget {budget:.0f} s)", flush=True)
    try:
        if _run_group(cmd, env, budget + GRACE_S) != 0:
            status = "error"
    except subprocess.TimeoutExpired:
        status = "killed"
    rec = {}
    if os.path.exists(path):
        with open(path) as f:
            rec = json.load(f)
    rec = {"status": status, "budget_s": budget, "wall_s": round(time.perf_counter() - t0, 1), **rec}
    if status == "killed":
        rec["hit_budget"] = True
        rec.setdefault("notes", []).append(f"killed {GRACE_S} s after its budget; the results above are what "
                                           "it had written")
    elif status is None:
        rec["status"] = ("skipped" if "skipped" in rec else "error" if "error" in rec else
                         "partial" if rec.get("hit_budget") else "ok")
    return rec


def _run_group(cmd, env, timeout):
    """subprocess.run with the child's whole process group killed on timeout."""
    p = subprocess.Popen(cmd, env=env, start_new_session=True)
    try:
        return p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        raise


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("--quick", action="store_true", help="tiny sizes, every part, any backend (CPU: the test)")
    p.add_argument("--json", help="output (default: $OUT/bench_gpu.json, else ./bench_gpu.json)")
    p.add_argument("--parts", default=",".join(PARTS), help=f"comma-separated subset of {','.join(PARTS)}")
    p.add_argument("--fast-config", default="configs/ur3e_sparse_her_fast.yaml")
    p.add_argument("--fast-threshold", type=float, default=0.8)
    p.add_argument("--budget-scale", type=float, default=1.0, help="multiply every part's budget")
    p.add_argument("--threads", type=int, default=0, help="MuJoCo C rollout threads (default: all cores)")
    p.add_argument("--cache", default=None, help="JAX compilation cache dir for the parts (default: none on a "
                   "full run, so compile times are real; a fresh temporary one with --quick)")
    # internal: a part's or a worker's process
    p.add_argument("--run-part", help=argparse.SUPPRESS)
    p.add_argument("--part-out", help=argparse.SUPPRESS)
    p.add_argument("--budget", type=float, help=argparse.SUPPRESS)
    p.add_argument("--c-worker", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--curves-worker", help=argparse.SUPPRESS)
    p.add_argument("--batches", help=argparse.SUPPRESS)
    p.add_argument("--steps", type=int, help=argparse.SUPPRESS)
    p.add_argument("--min-time", type=float, help=argparse.SUPPRESS)
    p.add_argument("--chunks", type=int, help=argparse.SUPPRESS)
    p.add_argument("--precision", help=argparse.SUPPRESS)
    a = p.parse_args(argv)

    if a.c_worker or a.curves_worker or a.run_part:
        # asp_jax first: it sets XLA_FLAGS (CPU fusion emitters off, as every asp_jax program runs) and the
        # compilation cache before jax starts a backend; after that it is too late (_runtime.py).
        import asp_jax  # noqa: F401

        if os.environ.get(NO_EMITTER_OPTION) == "1":
            from asp_jax import train

            train.compiler_options = lambda cfg: {}  # see _emitter_option_known
    if a.c_worker:
        c_worker([int(b) for b in a.batches.split(",")], a.steps, a.min_time, a.threads or os.cpu_count(), a.part_out)
        return 0
    if a.curves_worker:
        with open(a.curves_worker) as f:
            s = json.load(f)
        _write_json(a.part_out, curves(s["spec"], s["overrides"], a.chunks, a.precision))
        return 0
    if a.run_part:
        part = Part(a.part_out, a.budget)
        part.save()
        try:
            PART_FNS[a.run_part](QUICK if a.quick else FULL, part, a)
        except Exception as e:  # noqa: BLE001
            part.rec |= _err(e)
            part.save()
            traceback.print_exc()
        return 0

    names = [n.strip() for n in a.parts.split(",") if n.strip()]
    bad = [n for n in names if n not in PARTS]
    if bad:
        p.error(f"--parts: unknown {bad}; expected a subset of {list(PARTS)}")
    out_path = a.json or os.path.join(os.environ.get("OUT") or ".", "bench_gpu.json")
    tmp = tempfile.mkdtemp(prefix="bench_gpu_")
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    env["PYTHONPATH"] = os.pathsep.join([ROOT] + [x for x in env.get("PYTHONPATH", "").split(os.pathsep) if x])
    if a.cache is not None:
        env["JAX_COMPILATION_CACHE_DIR"] = a.cache
    elif a.quick:
        env.setdefault("JAX_COMPILATION_CACHE_DIR", os.path.join(tmp, "jaxcache"))
    else:
        env["JAX_COMPILATION_CACHE_DIR"] = ""
    workarounds = []
    if os.environ.get("ASP_JAX_FUSION_EMITTERS") != "1" and not _emitter_option_known(env):
        # Without the flag XLA keeps its default (fusion emitters on); whether MJX on the CPU is then still
        # ~100x slower with them on this jaxlib is part of what a_env's C comparison and e's CPU run show.
        env["ASP_JAX_FUSION_EMITTERS"] = "1"
        env[NO_EMITTER_OPTION] = "1"
        workarounds.append("this jaxlib has no xla_cpu_use_fusion_emitters option (asp_jax/_runtime.py and "
                           "train.compiler_options set it: XLA aborts): the parts ran with "
                           "ASP_JAX_FUSION_EMITTERS=1 and train.compiler_options -> {}")
        print(f"bench_gpu: {workarounds[-1]}", flush=True)
    budgets = {n: (QUICK_BUDGETS if a.quick else BUDGETS)[n] * a.budget_scale for n in names}
    t0 = time.perf_counter()
    doc = {"schema": "asp_jax bench_gpu 1", "issue": 19, "quick": a.quick, "argv": sys.argv[1:] if argv is None
           else list(argv), "started_utc": _now(),
           "info": {"host": socket.gethostname(), "python": platform.python_version(), "machine": platform.machine(),
                    "cpu_count": os.cpu_count(), "loadavg_start": os.getloadavg(), "nvidia_smi": _nvidia_smi(),
                    "versions": _versions(), "jax_platforms_env": os.environ.get("JAX_PLATFORMS"),
                    "compilation_cache": env["JAX_COMPILATION_CACHE_DIR"] or None, "workarounds": workarounds},
           "sizes": {k: v for k, v in (QUICK if a.quick else FULL).items() if k not in ("program_config",
                                                                                         "check_config")}
           | {"program_config": _cfg_label((QUICK if a.quick else FULL)["program_config"]),
              "check_config": _cfg_label((QUICK if a.quick else FULL)["check_config"])},
           "budgets_s": budgets, "parts": {}}
    _write_json(out_path, doc)
    try:
        for n in names:
            doc["parts"][n] = run_part(n, budgets[n], a, tmp, env)
            doc["total_s"] = round(time.perf_counter() - t0, 1)
            doc["targets"] = _targets(doc["parts"], a.quick)
            _write_json(out_path, doc)
            print(f"== {n}: {doc['parts'][n]['status']} in {doc['parts'][n]['wall_s']} s", flush=True)
    finally:
        doc["finished_utc"] = _now()
        doc["total_s"] = round(time.perf_counter() - t0, 1)
        doc["info"]["loadavg_end"] = os.getloadavg()
        doc["targets"] = _targets(doc["parts"], a.quick)
        _write_json(out_path, doc)
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"wrote {out_path} ({doc['total_s']} s)")
    print(json.dumps({"targets": doc["targets"], "status": {n: r["status"] for n, r in doc["parts"].items()}}))
    return 0


if __name__ == "__main__":
    sys.exit(main())

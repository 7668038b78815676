"""Throughput of the UR3e MJX env on CPU vs MuJoCo C ``mujoco.rollout`` on the same model (SPEC §7).

For each batch size B: one compiled program (AOT: ``jit(f).lower(...).compile()``, compile seconds
reported apart) runs ``T`` env steps of ``vmap(env.step)`` under ``lax.scan`` (each env step = 10 physics
steps at 0.01 s plus the env's own work: action scaling, targets, observation, reward, NaN guard); it is
called repeatedly for at least ``--min-time`` seconds with ``block_until_ready``. MuJoCo C rolls out the
same B × T·10 physics steps with the same kind of PD targets through ``mujoco.rollout`` on all cores
(one MjData per thread; no env logic, so the comparison favours C). Both count physics steps per second;
``ratio`` = MJX / C at the same B. ``--emitters both`` also compiles each MJX program with XLA's CPU
fusion emitters on (per-program ``compiler_options``), the ~100x regression ``asp_jax._runtime`` avoids.

``--physics`` picks the env's physics (``UR3e(physics=...)``): ``fast`` (default: 9 of the 10 substeps by
the env's scalar ``ChainDynamics``, the last by ``mjx.step``), ``chain`` (all 10 by ``ChainDynamics``, no MJX)
and/or ``mjx`` (all 10 by ``mjx.step``); ``both`` means all three.
``--check`` first runs fast and chain beside mjx from the same states and actions and prints the largest
differences. ``--devices N`` exposes N host devices to XLA (set before jax starts) and shards the batch
over them (``shard_batch`` below); B must be a multiple of N.

    python bench/bench_env.py --quick          # ~1-2 min: B = 64, 1024, every physics, + --check
    python bench/bench_env.py --quick --emitters both   # + emitters on at B = 64
    python bench/bench_env.py                  # B = 1 ... 2048, every physics
    python bench/bench_env.py --quick --devices 2      # batch sharded over 2 host devices
    python bench/bench_env.py --batch --reach 2000   # only the goal-space reachability check (IK)
    python bench/bench_env.py --batch 64 1024 --box  # + the box task's wall check (issue 40 (a)), its cost
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import sys
import time

os.environ.setdefault("JAX_COMPILATION_CACHE_DIR", "")  # measure real compile times, not cache hits
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _early_devices(argv) -> int:
    """``--devices N`` must reach XLA_FLAGS before jax initialises, so it is read before the imports."""
    for i, a in enumerate(argv):
        if a == "--devices" and i + 1 < len(argv):
            return int(argv[i + 1])
        if a.startswith("--devices="):
            return int(a.split("=", 1)[1])
    return 1


_N_DEVICES = _early_devices(sys.argv[1:])
if _N_DEVICES > 1:
    from asp_jax.sharding import host_device_flags  # noqa: E402  (before jax's backend starts)

    os.environ["XLA_FLAGS"] = host_device_flags(_N_DEVICES, os.environ.get("XLA_FLAGS", ""))

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from jax.sharding import Mesh, NamedSharding  # noqa: E402
from jax.sharding import PartitionSpec as P  # noqa: E402
from mujoco import rollout  # noqa: E402

import asp_jax  # noqa: E402,F401  (sets XLA_FLAGS before jax initialises)
from asp_jax import _runtime  # noqa: E402
from asp_jax.envs.ur3e import PHYSICS, UR3e, task  # noqa: E402
from tests._ik import ik_distance  # noqa: E402  (repository root is on sys.path)

# B >= 2048 can hang in an MJX program's first call (main thread in block_until_ready, every XLA pool
# thread idle, no CPU use). Not MuJoCo C's rollout: it hung at B = 2048 with the rollout moved to a
# spawned process too (2026-12-16). Both physics lower mjx.step's Cholesky to batched LAPACK calls
# (lapack_spotrf_ffi, lapack_strsm_ffi); two independent batched cho_factor/cho_solve chains in one jit
# hang alone, without MuJoCo, at B = 4096 (1 of 1 runs) and 2048 (1 of 3), never at <= 1024 or as one
# chain: the jaxlib 0.10.x batched-LAPACK pool deadlock asp_jax._runtime works around for QR only.
FULL_B = (1, 4, 16, 64, 256, 1024, 2048)
QUICK_B = (64, 1024)


# -- the batch axis over N host devices (data parallel; batched envs need no communication) ----------


def batch_mesh(n: int | None = None, axis: str = "batch"):
    """A 1-D mesh over the first ``n`` CPU devices (all if None)."""
    devices = jax.devices("cpu")
    n = len(devices) if n is None else n
    if n > len(devices):
        raise ValueError(f"{n} devices asked for, jax has {len(devices)}; set XLA_FLAGS with "
                         f"host_device_flags({n}) before jax starts")
    return Mesh(np.array(devices[:n]), (axis,))


def _spec(ndim: int, axis: int, name: str):
    axis = axis % ndim
    return P(*([None] * axis + [name]))


def _shardings(mesh, tree, axes):
    """NamedSharding per leaf: ``axes`` is one int for every leaf or a tuple, one int per top-level entry.
    Leaves of rank 0 or whose batch axis is absent are replicated."""
    name = mesh.axis_names[0]

    def one(x, axis):
        ndim = getattr(x, "ndim", 0)
        if ndim == 0 or axis is None or not -ndim <= axis < ndim or x.shape[axis] == 0:
            return NamedSharding(mesh, P())
        if x.shape[axis] % mesh.size:
            raise ValueError(f"batch axis {axis} of shape {x.shape} is not a multiple of {mesh.size} devices")
        return NamedSharding(mesh, _spec(ndim, axis, name))

    if isinstance(axes, int) or axes is None:
        return jax.tree.map(lambda x: one(x, axes), tree)
    if len(axes) != len(tree):
        raise ValueError(f"{len(axes)} axes for {len(tree)} entries")
    return type(tree)(jax.tree.map(lambda x, a=a: one(x, a), t) for t, a in zip(tree, axes))


def shard_batch(fn, mesh, args: tuple, in_axes=0, out_axes=0, **jit_kwargs):
    """``jax.jit(fn)`` with the batch axis of every input and output split over ``mesh`` (data parallel:
    XLA partitions the program; batched envs need no communication), and ``args`` placed accordingly.

    ``in_axes``/``out_axes``: the batch axis, one int for all leaves or a tuple with one int per positional
    argument / output entry. Returns ``(jitted_fn, placed_args)``. A leaf with no batch axis (rank 0,
    or size 0 such as MJX's empty constraint arrays) is replicated."""
    in_sh = _shardings(mesh, tuple(args), in_axes)
    placed = tuple(jax.device_put(a, s) for a, s in zip(args, in_sh))
    out_shape = jax.eval_shape(fn, *args)
    out_sh = _shardings(mesh, out_shape, out_axes)
    return jax.jit(fn, in_shardings=in_sh, out_shardings=out_sh, **jit_kwargs), placed


def _actions(key: jax.Array, T: int, B: int) -> jax.Array:
    return jax.random.uniform(key, (T, B, task.ACTION_DIM), minval=-1.0, maxval=1.0)  # [T, B, 5]


def bench_mjx(env: UR3e, B: int, T: int, min_time: float, emitters: bool | None, devices: int = 1) -> dict:
    step = jax.vmap(env.step)

    def run(state, actions):
        def body(s, a):
            s = step(s, a)
            return s, s.reward

        return jax.lax.scan(body, state, actions)

    keys = jax.random.split(jax.random.PRNGKey(0), B)
    state = jax.jit(jax.vmap(lambda k: env.reset(k, init=env.sample_init(k))))(keys)
    actions = _actions(jax.random.PRNGKey(1), T, B)
    opts = None if emitters is None else {"xla_cpu_use_fusion_emitters": emitters}
    jitted = jax.jit(run)
    if devices > 1:  # batch axis: 0 of the state, 1 of the [T, B, 5] actions
        jitted, (state, actions) = shard_batch(run, batch_mesh(devices), (state, actions), in_axes=(0, 1),
                                               out_axes=(0, 1))
    t0 = time.perf_counter()
    compiled = jitted.lower(state, actions).compile(compiler_options=opts)
    compile_s = time.perf_counter() - t0
    state, r = compiled(state, actions)  # warm-up
    jax.block_until_ready(r)
    calls, t0 = 0, time.perf_counter()
    while True:
        state, r = compiled(state, actions)
        jax.block_until_ready(r)
        calls += 1
        elapsed = time.perf_counter() - t0
        if elapsed >= min_time:
            break
    if not bool(jnp.all(jnp.isfinite(state.obs))):
        raise RuntimeError("MJX benchmark produced non-finite observations")
    env_steps = calls * T * B
    return {"compile_s": compile_s, "env_steps_per_s": env_steps / elapsed,
            "physics_steps_per_s": env_steps * task.N_FRAMES / elapsed, "seconds": elapsed}


def bench_c(mj: mujoco.MjModel, B: int, T: int, min_time: float, nthread: int) -> dict:
    rng = np.random.default_rng(0)
    nstep = T * task.N_FRAMES
    q = np.zeros((B, mj.nq))
    q[:, :5] = rng.uniform(task.JOINT_LOW, task.JOINT_HIGH, (B, 5))
    d = mujoco.MjData(mj)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty((B, mujoco.mj_stateSize(mj, spec)))
    for i in range(B):
        d.qpos[:] = q[i]
        d.qvel[:] = 0
        mujoco.mj_getState(mj, d, state0[i], spec)
    # PD targets held for 10 physics steps, moving by up to 3 deg per decision (like the env's actions).
    deltas = rng.uniform(-1, 1, (B, T, 5)) * task.MAX_DELTA
    targets = np.clip(q[:, None, :5] + np.cumsum(deltas, axis=1), task.JOINT_LOW, task.JOINT_HIGH)
    ctrl = np.zeros((B, nstep, mj.nu))
    ctrl[:, :, :5] = np.repeat(targets, task.N_FRAMES, axis=1)
    datas = [mujoco.MjData(mj) for _ in range(nthread)]
    out = np.empty((B, nstep, state0.shape[1]))
    with rollout.Rollout(nthread=nthread) as r:
        r.rollout(mj, datas, state0, ctrl, state=out)  # warm-up (thread pool, page faults)
        calls, t0 = 0, time.perf_counter()
        while True:
            r.rollout(mj, datas, state0, ctrl, state=out)
            calls += 1
            elapsed = time.perf_counter() - t0
            if elapsed >= min_time:
                break
    if not np.all(np.isfinite(out)):
        raise RuntimeError("MuJoCo C rollout produced non-finite states")
    return {"physics_steps_per_s": calls * B * nstep / elapsed, "nthread": nthread}


def check_equivalence(B: int = 64, T: int = 50) -> dict:
    """``physics="fast"`` and ``"chain"`` vs ``"mjx"``: same random inits, goals and actions; largest differences."""
    envs = {p: UR3e(reward="dense", init="random", physics=p) for p in PHYSICS}
    keys = jax.random.split(jax.random.PRNGKey(3), B)
    actions = _actions(jax.random.PRNGKey(4), T, B)

    def roll(env):
        def run(keys, actions):
            s = jax.vmap(lambda k: env.reset(k, init=env.sample_init(k)))(keys)

            def body(s, a):
                s = jax.vmap(env.step)(s, a)
                return s, (s.obs, s.reward, s.pipeline_state.site_xpos, s.pipeline_state.time)

            return jax.lax.scan(body, s, actions)[1]

        return jax.jit(run)(keys, actions)

    om, rm, sm, tm = roll(envs["mjx"])
    d = lambda a, b: float(jnp.max(jnp.abs(a - b)))  # noqa: E731
    out = {"B": B, "T": T, "max_abs_qvel_rad_s": float(jnp.max(jnp.abs(om[..., 6:12])))}
    for p in ("fast", "chain"):
        of, rf, sf, tf = roll(envs[p])
        out[p] = {"max_obs_qpos_rad": d(of[..., :6], om[..., :6]),
                  "max_obs_qvel_rad_s": d(of[..., 6:12], om[..., 6:12]), "max_obs_gripper": d(of[..., 12], om[..., 12]),
                  "max_obs_ee_m": d(of[..., 13:], om[..., 13:]),
                  "max_reward": d(rf, rm), "max_site_xpos_m": d(sf, sm), "max_time_s": d(tf, tm)}
    return out


def reachability(mj: mujoco.MjModel, n: int) -> dict:
    """Fraction of n goals per sampler that damped least-squares IK brings within 0.05 m (and 0.01 m)."""
    rng = np.random.default_rng(0)
    out = {}
    for sampler in task.GOAL_SAMPLERS:
        goals = task.sample_goal_from_unit(rng.random((n, 3)), sampler)
        dist = np.array([ik_distance(mj, g, seed=i) for i, g in enumerate(goals)])
        out[sampler] = {"n": n, "within_0.05": float(np.mean(dist < task.SUCCESS_RADIUS)),
                        "within_0.01": float(np.mean(dist < 0.01)), "max_m": float(dist.max())}
    return out


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="B = 64, 1024 (emitters on only at B = 64) and --check")
    p.add_argument("--batch", type=int, nargs="*", help="batch sizes (default 1 ... 2048)")
    p.add_argument("--steps", type=int, default=10, help="env steps per compiled call (T)")
    p.add_argument("--min-time", type=float, default=1.5, help="seconds of timed calls per measurement")
    p.add_argument("--emitters", choices=("off", "on", "both", "default"), default="off",
                   help="XLA CPU fusion emitters per program (default: whatever XLA_FLAGS says)")
    p.add_argument("--threads", type=int, default=os.cpu_count(), help="MuJoCo C rollout threads")
    p.add_argument("--reach", type=int, default=0, metavar="N",
                   help="also check N goals per sampler for reachability by IK (MuJoCo C)")
    p.add_argument("--physics", choices=(*PHYSICS, "both"), default="both", help="env physics to time")
    p.add_argument("--devices", type=int, default=1, help="host devices to shard the batch over (XLA_FLAGS)")
    p.add_argument("--check", action="store_true", help="compare fast and chain vs mjx physics first (on with --quick)")
    p.add_argument("--box", action="store_true",
                   help="also time each physics with the box's wall check (hard_region=box, issue 40 (a))")
    p.add_argument("--json", help="also write the results here")
    args = p.parse_args(argv)
    batches = args.batch if args.batch is not None else (QUICK_B if args.quick else FULL_B)
    modes = {"off": [False], "on": [True], "both": [False, True], "default": [None]}[args.emitters]
    physics = PHYSICS if args.physics == "both" else (args.physics,)
    if args.devices != _N_DEVICES or (args.devices > 1 and len(jax.devices()) != args.devices):
        raise SystemExit(f"--devices {args.devices}: XLA has {len(jax.devices())} devices")
    regions = ("none", "box") if args.box else ("none",)
    envs = {(p, r): UR3e(reward="dense", init="random", physics=p, hard_region=r) for p in physics for r in regions}
    mj = next(iter(envs.values())).mj_model
    info = {
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(),
        "jax": jax.__version__, "mujoco": mujoco.__version__, "xla_flags": os.environ.get("XLA_FLAGS", ""),
        "fusion_emitters_disabled_by_env": _runtime.fusion_emitters_disabled(),
        "loadavg": os.getloadavg(), "argv": sys.argv[1:], "devices": len(jax.devices()),
    }
    print(json.dumps(info))
    check = None
    if (args.check or args.quick) and batches:
        check = check_equivalence()
        print("fast and chain vs mjx physics (same inits/actions):", json.dumps(check), flush=True)
    rows = []
    print(f"{'B':>5} {'physics':>11} {'emitters':>8} {'compile s':>9} {'MJX env st/s':>13} {'MJX phys st/s':>14} "
          f"{'C phys st/s':>12} {'ratio':>6}")
    for B in batches:
        if B % args.devices:
            print(f"{B:>5} skipped: not a multiple of --devices {args.devices}")
            continue
        c = bench_c(mj, B, args.steps, args.min_time, args.threads)
        for (ph, region), env in envs.items():
            for em in modes:
                if em is True and (ph != "mjx" or region != "none" or (args.quick and B != batches[0])):
                    continue
                steps = args.steps if em is not True else 1  # emitters on is ~100x slower: keep it short
                r = bench_mjx(env, B, steps, args.min_time, em, args.devices)
                ratio = r["physics_steps_per_s"] / c["physics_steps_per_s"]
                label = {None: "default", False: "off", True: "on"}[em]
                rows.append({"B": B, "physics": ph, "hard_region": region, "emitters": label, **r,
                             "c_physics_steps_per_s": c["physics_steps_per_s"], "ratio": ratio})
                name = ph if region == "none" else f"{ph}+{region}"
                print(f"{B:>5} {name:>11} {label:>8} {r['compile_s']:>9.1f} {r['env_steps_per_s']:>13.0f} "
                      f"{r['physics_steps_per_s']:>14.0f} {c['physics_steps_per_s']:>12.0f} {ratio:>6.2f}",
                      flush=True)
    best_c = max((r["c_physics_steps_per_s"] for r in rows), default=0.0)
    for r in rows:  # the wall check's cost: env steps/s with it over without, same physics, B and emitters
        if r["hard_region"] == "box":
            base = next(b for b in rows if b["hard_region"] == "none" and
                        (b["B"], b["physics"], b["emitters"]) == (r["B"], r["physics"], r["emitters"]))
            r["box_over_plain"] = r["env_steps_per_s"] / base["env_steps_per_s"]
            print(f"box wall check, B={r['B']} {r['physics']}: {r['box_over_plain']:.3f} x the plain reach's "
                  f"env steps/s")
    for ph in physics:
        best = max((r for r in rows if r["emitters"] != "on" and r["physics"] == ph and r["hard_region"] == "none"),
                   key=lambda r: r["physics_steps_per_s"], default=None)
        if best:
            print(f"best {ph}: {best['physics_steps_per_s']:.0f} physics steps/s at B={best['B']}; best C: "
                  f"{best_c:.0f}; ratio best/best = {best['physics_steps_per_s'] / best_c:.2f}")
    print(f"loadavg after {os.getloadavg()}")
    reach = reachability(mj, args.reach) if args.reach else None
    if reach:
        print("reachability (IK within the joint ranges):", json.dumps(reach))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"info": info, "check": check, "rows": rows, "reach": reach}, f, indent=1)


if __name__ == "__main__":
    main()

"""Gymnasium UR3e env and Stable-Baselines3 vs asp_jax: env throughput, HER + TD3 end to end, memory.

(a) ``throughput``: env steps/s of the Gymnasium env (``asp_jax.apps.gym.UR3eReachEnv``, MuJoCo C, one env;
    and SB3's ``DummyVecEnv`` of N), MJX batched (``bench_env.bench_mjx``: AOT-compiled ``vmap(env.step)``
    under ``lax.scan``, compile time apart) and ``mujoco.rollout`` on all cores (``bench_env.bench_c``, no
    env logic), same model, same process; ratios printed. 1 env step = 10 physics steps.
(b) ``e2e``: HER + TD3 on UR3e sparse, thesis Table 7.2 (TD3, lr 0.001 actor and critic, Gaussian
    exploration std 0.4, 50 gradient steps per episode, batch 64, ``future``, k = 4) with hidden [256, 256],
    buffer 1e6, episodes of at most 150 decisions (Table 7.1: Bob's limit 150 or 200), home initial state.
    SB3 (``TD3`` + ``HerReplayBuffer``, one env, one seed) vs asp_jax (``asp_jax.train.run``,
    ``curriculum.name = her``; 1 and 5 seeds, ``--num-envs`` parallel episodes per seed). Both evaluate every
    100 episodes (per seed) on 20 goals from the spherical sampler, from home, deterministic policy (SPEC
    §4; SB3 through a callback on a separate ``UR3eReachEnv``). Each run is its own subprocess with a
    wall-clock budget counted from process start (imports and compilation included; asp_jax's start-up =
    build + compile is reported apart); reported: success at the budget, wall-clock and env steps (per seed)
    to mean eval success 0.5 and 0.8 (``-`` = not reached within the budget).
(c) memory: peak RSS of each run's process (``resource.getrusage``) and replay bytes per seed
    (``asp_jax.replay.memory_bytes``; SB3: the arrays of its ``HerReplayBuffer``).

    python bench/bench_gym_vs_sb3.py --quick            # < 5 min: B = 64, 1024; sb3 and asp-1 for 90 s each
    python bench/bench_gym_vs_sb3.py --only throughput  # B = 1 ... 2048
    python bench/bench_gym_vs_sb3.py --only e2e --budget 600 --json runs/gym_vs_sb3.json
"""

from __future__ import annotations

import argparse
import csv
import datetime
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

T_PROCESS = time.perf_counter()
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

EP_LEN = 150
EVAL_EVERY = 100
EVAL_GOALS = 20
TABLE_7_2 = {"lr": 1e-3, "noise_std": 0.4, "updates_per_episode": 50, "batch_size": 64, "strategy": "future",
             "k": 4, "hidden": [256, 256], "buffer_size": 1_000_000, "episode_length": EP_LEN}
THRESHOLDS = (0.5, 0.8)


# -- (a) throughput ---------------------------------------------------------------------------------
def bench_gym(steps: int, seed: int = 0) -> dict:
    """One ``UR3eReachEnv`` (no wrappers), random actions, reset on termination."""
    import numpy as np

    from asp_jax.apps.gym import UR3eReachEnv

    env = UR3eReachEnv()
    env.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, (steps, 5)).astype(np.float32)
    for a in actions[:100]:  # warm-up
        env.step(a)
    t0 = time.perf_counter()
    for a in actions:
        if env.step(a)[2]:
            env.reset()
    dt = time.perf_counter() - t0
    return {"env_steps_per_s": steps / dt, "seconds": dt}


def bench_vec(n: int, steps: int, seed: int = 0) -> dict | None:
    """SB3's DummyVecEnv of n ``asp_jax/UR3eReach-v0`` (TimeLimit 150, auto-reset): env steps/s over all n."""
    try:
        from stable_baselines3.common.vec_env import DummyVecEnv
    except ImportError:
        return None
    import gymnasium
    import numpy as np

    import asp_jax.apps.gym  # noqa: F401  (registers the ids)

    venv = DummyVecEnv([lambda: gymnasium.make("asp_jax/UR3eReach-v0") for _ in range(n)])
    venv.seed(seed)
    venv.reset()
    calls = max(1, steps // n)
    actions = np.random.default_rng(seed).uniform(-1, 1, (calls, n, 5)).astype(np.float32)
    for a in actions[:10]:
        venv.step(a)
    t0 = time.perf_counter()
    for a in actions:
        venv.step(a)
    dt = time.perf_counter() - t0
    venv.close()
    return {"n": n, "env_steps_per_s": calls * n / dt, "seconds": dt}


def throughput(batches, steps: int, min_time: float, gym_steps: int, vec_n: int, threads: int) -> list[dict]:
    import bench_env  # the MJX and mujoco.rollout measurements of bench/bench_env.py
    import mujoco

    from asp_jax.envs.ur3e import UR3e, task

    g = bench_gym(gym_steps)
    v = bench_vec(vec_n, gym_steps)
    print(f"Gymnasium UR3eReachEnv, 1 env: {g['env_steps_per_s']:.0f} env steps/s", flush=True)
    if v:
        print(f"SB3 DummyVecEnv x {vec_n}: {v['env_steps_per_s']:.0f} env steps/s")
    else:
        print("SB3 not installed: DummyVecEnv skipped")
    # All mujoco.rollout measurements first, before JAX starts its backend: rollout hung (all threads in
    # futex wait) after JAX had run in the same process, here at B = 2048 or below and in bench_env.py at 4096.
    mj = mujoco.MjModel.from_xml_path(str(task.model_path()))
    c_rates = {B: bench_env.bench_c(mj, B, steps, min_time, threads)["physics_steps_per_s"] / 10 for B in batches}
    env = UR3e(reward="sparse", init="random")
    rows = []
    print(f"{'B':>5} {'compile s':>9} {'MJX env st/s':>13} {'rollout env st/s':>16} {'MJX/gym':>8} "
          f"{'rollout/gym':>11} {'MJX/rollout':>11}")
    for B in batches:
        m = bench_env.bench_mjx(env, B, steps, min_time, None)
        c_env = c_rates[B]
        row = {"B": B, "mjx_compile_s": m["compile_s"], "mjx_env_steps_per_s": m["env_steps_per_s"],
               "rollout_env_steps_per_s": c_env, "rollout_threads": threads,
               "gym_env_steps_per_s": g["env_steps_per_s"],
               "dummyvec_env_steps_per_s": v["env_steps_per_s"] if v else None, "dummyvec_n": vec_n,
               "mjx_over_gym": m["env_steps_per_s"] / g["env_steps_per_s"],
               "rollout_over_gym": c_env / g["env_steps_per_s"], "mjx_over_rollout": m["env_steps_per_s"] / c_env}
        rows.append(row)
        print(f"{B:>5} {m['compile_s']:>9.1f} {m['env_steps_per_s']:>13.0f} {c_env:>16.0f} "
              f"{row['mjx_over_gym']:>8.2f} {row['rollout_over_gym']:>11.2f} {row['mjx_over_rollout']:>11.2f}",
              flush=True)
    return rows


# -- (b) end to end: workers (each in its own process) ----------------------------------------------
def asp_config(seeds: int, num_envs: int, seed: int = 0) -> dict:
    return {
        "name": f"bench_her_s{seeds}",
        "env": {"name": "ur3e", "reward": "sparse", "init": "home", "goal_sampler": "spherical"},
        "curriculum": {"name": "her", "her": {"strategy": "future", "k": 4}},
        "td3": {"algo": "td3", "actor_lr": 1e-3, "critic_lr": 1e-3, "expl_noise": 0.4, "batch_size": 64,
                "buffer_size": 1_000_000, "hidden": 256, "layers": 2, "max_steps": EP_LEN, "train_freq": 50,
                "train_freq_unit": "episode"},
        "train": {"episodes": 1_000_000, "num_envs": num_envs, "seeds": seeds, "seed": seed,
                  "eval_every": EVAL_EVERY, "eval_goals": EVAL_GOALS, "checkpoint_every": 0},
    }


def peak_rss_bytes() -> int:
    """This process's peak RSS: VmHWM (Linux), else ``ru_maxrss``. Not ``ru_maxrss`` on Linux: it keeps
    the RSS of the forked parent across exec, so a worker started by a parent holding JAX reads 1.3 GB."""
    try:
        with open("/proc/self/status") as f:
            return next(int(ln.split()[1]) * 1024 for ln in f if ln.startswith("VmHWM:"))
    except (OSError, StopIteration):
        import resource

        scale = 1 if sys.platform == "darwin" else 1024
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * scale


def _finish(out: Path, extra: dict) -> None:
    rss = peak_rss_bytes()
    (out / "worker.json").write_text(json.dumps({"peak_rss_bytes": rss, **extra}))
    sys.stdout.flush()
    os._exit(0)  # asp_jax's train.run is still running in its thread: stop the whole process here


def worker_asp(out: Path, seeds: int, num_envs: int, budget: float) -> None:
    import threading

    from asp_jax import config as C
    from asp_jax import replay, train
    from asp_jax.program import Program, bob_example

    cfg = C.from_dict(asp_config(seeds, num_envs))
    per_seed = replay.memory_bytes(cfg.td3.buffer_size, bob_example(Program.build(cfg).env))
    run_dir = out / "run"
    err: list = []

    def target():
        try:
            train.run(cfg, run_dir, progress_fn=None)
        except BaseException as e:  # noqa: BLE001 - reported by the parent
            err.append(repr(e))

    threading.Thread(target=target, daemon=True).start()
    metrics, first_seen = run_dir / "metrics.csv", None
    while time.perf_counter() - T_PROCESS < budget and not err:
        if first_seen is None and metrics.exists():
            first_seen = time.perf_counter() - T_PROCESS
        time.sleep(0.2)
    _finish(out, {"replay_bytes_per_seed": per_seed, "metrics_first_seen_s": first_seen, "error": err})


def sb3_eval_success(model, eval_env, goal_rng, n_goals: int, ep_len: int) -> float:
    """SB3's side of the evaluation (SPEC §4): ``n_goals`` goals of the spherical sampler from home, the
    deterministic policy for at most ``ep_len`` steps on ``eval_env`` (a ``UR3eReachEnv``); success rate."""
    import numpy as np

    from asp_jax.envs.ur3e import task

    goals = task.spherical_goal(goal_rng.random((n_goals, 3))).astype(np.float32)
    wins = 0
    for g in goals:
        obs, _ = eval_env.reset(options={"init": "home", "goal": g})
        for _ in range(ep_len):
            a, _ = model.predict(obs, deterministic=True)
            obs, _, term, _, info = eval_env.step(a)
            if term:
                wins += bool(info["is_success"])
                break
    return wins / n_goals


def worker_sb3(out: Path, budget: float, seed: int = 0, torch_threads: int | None = None) -> None:
    import gymnasium
    import numpy as np
    import torch
    from stable_baselines3 import TD3, HerReplayBuffer
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.noise import NormalActionNoise

    import asp_jax.apps.gym as G

    if torch_threads:
        torch.set_num_threads(torch_threads)
    env = gymnasium.make("asp_jax/UR3eReach-v0", max_episode_steps=EP_LEN)
    eval_env = G.UR3eReachEnv(reward="sparse")
    goal_rng = np.random.default_rng(10_000 + seed)
    model = TD3(
        "MultiInputPolicy", env, learning_rate=1e-3, buffer_size=1_000_000, batch_size=64, gamma=0.99,
        tau=0.005, train_freq=(1, "episode"), gradient_steps=50, policy_delay=2, target_policy_noise=0.2,
        target_noise_clip=0.5, action_noise=NormalActionNoise(np.zeros(5), 0.4 * np.ones(5)),
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs={"n_sampled_goal": 4, "goal_selection_strategy": "future"},
        policy_kwargs={"net_arch": [256, 256]}, seed=seed, device="cpu", verbose=0,
    )
    rb = model.replay_buffer
    rb_bytes = sum(v.nbytes for v in rb.observations.values()) + sum(v.nbytes for v in rb.next_observations.values())
    rb_bytes += sum(getattr(rb, k).nbytes for k in ("actions", "rewards", "dones", "timeouts", "ep_start", "ep_length"))
    rows: list[dict] = []

    def evaluate() -> float:
        return sb3_eval_success(model, eval_env, goal_rng, EVAL_GOALS, EP_LEN)

    class Cb(BaseCallback):
        def _on_training_start(self) -> None:
            self.t0, self.episodes = time.perf_counter(), 0
            self.startup = self.t0 - T_PROCESS

        def _on_step(self) -> bool:
            self.episodes += int(np.sum(self.locals["dones"]))
            if self.episodes >= (len(rows) + 1) * EVAL_EVERY:
                rows.append({"seed": seed, "episode": self.episodes, "env_steps": self.num_timesteps,
                             "wall_time": round(time.perf_counter() - self.t0, 3), "eval_success": evaluate()})
                with open(out / "metrics.csv", "w", newline="") as f:
                    w = csv.DictWriter(f, fieldnames=list(rows[0]))
                    w.writeheader()
                    w.writerows(rows)
            return time.perf_counter() - T_PROCESS < budget

    cb = Cb()
    model.learn(total_timesteps=10**9, callback=cb)
    _finish(out, {"replay_bytes_per_seed": int(rb_bytes), "startup_s": cb.startup, "torch_threads":
                  torch.get_num_threads(), "env_steps": int(model.num_timesteps),
                  "gradient_steps": int(model._n_updates)})


# -- (b) end to end: the parent -----------------------------------------------------------------------
def read_metrics(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with open(path) as f:
        return [{k: float(v) for k, v in r.items() if k in ("seed", "episode", "env_steps", "wall_time",
                                                             "eval_success")} for r in csv.DictReader(f)]


def curve(rows: list[dict]) -> list[dict]:
    """Mean over seeds per evaluation: [{episode, env_steps (mean per seed), wall_time, eval_success}]."""
    by_ep: dict[float, list[dict]] = {}
    for r in rows:
        by_ep.setdefault(r["episode"], []).append(r)
    out = []
    for ep in sorted(by_ep):
        rs = by_ep[ep]
        out.append({"episode": ep, "env_steps": sum(r["env_steps"] for r in rs) / len(rs),
                    "wall_time": max(r["wall_time"] for r in rs),
                    "eval_success": sum(r["eval_success"] for r in rs) / len(rs), "seeds": len(rs)})
    return out


def time_to(points: list[dict], threshold: float, offset: float = 0.0) -> dict | None:
    """First evaluation with mean success >= threshold: wall-clock (+ offset = start-up) and env steps."""
    for p in points:
        if p["eval_success"] >= threshold:
            return {"wall_s": p["wall_time"] + offset, "env_steps_per_seed": p["env_steps"], "episode": p["episode"]}
    return None


def run_worker(kind: str, budget: float, seeds: int = 1, num_envs: int = 20, torch_threads: int | None = None) -> dict:
    out = Path(tempfile.mkdtemp(prefix=f"bench_{kind}_s{seeds}_"))
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", kind, "--worker-out", str(out),
           "--budget", str(budget), "--seeds", str(seeds), "--num-envs", str(num_envs)]
    if torch_threads:
        cmd += ["--torch-threads", str(torch_threads)]
    t0 = time.perf_counter()
    env = {**os.environ, "JAX_COMPILATION_CACHE_DIR": ""}  # measure real compilation, not cache hits
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=budget + 300, env=env)
    wall = time.perf_counter() - t0
    info = json.loads((out / "worker.json").read_text()) if (out / "worker.json").exists() else {}
    if proc.returncode or not info:
        info["stderr_tail"] = proc.stderr[-2000:]
    rows = read_metrics(out / ("run/metrics.csv" if kind == "asp" else "metrics.csv"))
    pts = curve(rows)
    if kind == "asp":
        # wall_time in metrics.csv counts from the end of compilation; the worker saw the file appear
        # ``metrics_first_seen_s`` after process start (0.2 s polling), so start-up = that - first wall_time.
        seen = info.get("metrics_first_seen_s")
        startup = (seen - pts[0]["wall_time"]) if (seen and pts) else None
    else:
        startup = info.get("startup_s")
    off = startup or 0.0
    last = pts[-1] if pts else None
    res = {"kind": kind, "seeds": seeds, "num_envs": num_envs if kind == "asp" else 1, "budget_s": budget,
           "process_wall_s": wall, "startup_s": startup, "evaluations": len(pts),
           "final_success": last["eval_success"] if last else None,
           "env_steps_per_seed": last["env_steps"] if last else info.get("env_steps", 0),
           "steady_env_steps_per_s_per_seed": (last["env_steps"] / last["wall_time"]) if last else None,
           "to": {str(t): time_to(pts, t, off) for t in THRESHOLDS}, "curve": pts, "out": str(out),
           **{k: v for k, v in info.items()}}
    return res


def end_to_end(budget: float, num_envs: int, runs: list[str], torch_threads: int | None = None) -> list[dict]:
    results = []
    print(f"{'run':>10} {'startup s':>9} {'evals':>5} {'env st/seed':>11} {'st/s/seed':>9} {'success':>7} "
          f"{'t->0.5 s':>9} {'t->0.8 s':>9} {'peak RSS MiB':>12} {'replay MiB/seed':>15}")
    for name in runs:
        kind, seeds = ("sb3", 1) if name == "sb3" else ("asp", int(name.split("-")[1]))
        r = run_worker(kind, budget, seeds, num_envs, torch_threads)
        results.append({"name": name, **r})

        def fmt(x, spec):
            return format(x, spec) if x is not None else "-"

        t = {k: (v["wall_s"] if v else None) for k, v in r["to"].items()}
        print(f"{name:>10} {fmt(r['startup_s'], '9.1f')} {r['evaluations']:>5} {r['env_steps_per_seed']:>11.0f} "
              f"{fmt(r['steady_env_steps_per_s_per_seed'], '9.0f')} {fmt(r['final_success'], '7.2f')} "
              f"{fmt(t['0.5'], '9.0f')} {fmt(t['0.8'], '9.0f')} "
              f"{fmt(r.get('peak_rss_bytes', 0) / 2**20, '12.0f')} "
              f"{fmt(r.get('replay_bytes_per_seed', 0) / 2**20, '15.0f')}",
              flush=True)
        if r.get("error") or r.get("stderr_tail"):
            print("  worker problem:", r.get("error"), r.get("stderr_tail", "")[-500:])
    return results


def machine_info() -> dict:
    from importlib import metadata

    vers = {}
    for p in ("jax", "jaxlib", "mujoco", "mujoco-mjx", "brax", "gymnasium", "stable_baselines3", "torch"):
        try:
            vers[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            vers[p] = None
    cpu = platform.processor()
    try:
        cpu = next(ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {"date": datetime.datetime.now().isoformat(timespec="seconds"), "cpu": cpu,
            "cores": os.cpu_count(), "loadavg": os.getloadavg(), "xla_flags": os.environ.get("XLA_FLAGS", ""),
            "versions": vers, "argv": sys.argv[1:]}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="< 5 min: B = 64, 1024; e2e sb3 and asp-1, 90 s each")
    p.add_argument("--only", choices=("throughput", "e2e"), help="run one part")
    p.add_argument("--batch", type=int, nargs="*", help="MJX / rollout batch sizes (default 1 ... 2048)")
    p.add_argument("--steps", type=int, default=10, help="env steps per compiled MJX call / rollout")
    p.add_argument("--min-time", type=float, default=1.5, help="seconds per MJX / rollout measurement")
    p.add_argument("--gym-steps", type=int, default=5000, help="steps of the Gymnasium env measurements")
    p.add_argument("--vec-n", type=int, default=8, help="envs in SB3's DummyVecEnv")
    p.add_argument("--threads", type=int, default=os.cpu_count(), help="mujoco.rollout threads")
    p.add_argument("--budget", type=float, help="e2e wall-clock budget per run, s (default 600; quick 90)")
    p.add_argument("--num-envs", type=int, default=20, help="asp_jax: parallel episodes per seed (B)")
    p.add_argument("--runs", nargs="*", help="e2e runs: sb3, asp-S (default sb3 asp-1 asp-5; quick: sb3 asp-1)")
    p.add_argument("--torch-threads", type=int, help="SB3: torch.set_num_threads (default: torch's own choice)")
    p.add_argument("--json", help="also write the results here")
    p.add_argument("--worker", choices=("asp", "sb3"), help=argparse.SUPPRESS)
    p.add_argument("--worker-out", help=argparse.SUPPRESS)
    p.add_argument("--seeds", type=int, default=1, help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.worker:
        out = Path(args.worker_out)
        if args.worker == "asp":
            worker_asp(out, args.seeds, args.num_envs, args.budget)
        else:
            worker_sb3(out, args.budget, torch_threads=args.torch_threads)
        return
    info = machine_info()
    print(json.dumps(info))
    result: dict = {"info": info, "table_7_2": TABLE_7_2}
    if args.only in (None, "throughput"):
        batches = args.batch if args.batch is not None else ((64, 1024) if args.quick else (1, 16, 64, 256, 1024, 2048))
        result["throughput"] = throughput(batches, args.steps, 1.0 if args.quick else args.min_time,
                                          2000 if args.quick else args.gym_steps, args.vec_n, args.threads)
    if args.only in (None, "e2e"):
        budget = args.budget or (90.0 if args.quick else 600.0)
        runs = args.runs or (["sb3", "asp-1"] if args.quick else ["sb3", "asp-1", "asp-5"])
        result["e2e"] = end_to_end(budget, args.num_envs, runs, args.torch_threads)
    result["loadavg_after"] = os.getloadavg()
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()

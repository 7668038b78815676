"""Validates our TD3 and PPO against Stable-Baselines3 on Pendulum-v1 (thesis §5.3, done properly).

Both sides get the same hyperparameters, read from ``bench/configs/pendulum_{td3,ppo}.yaml``: the same
network sizes (ReLU MLPs), optimiser settings, noise, rollout sizes and the same number of env steps.
SB3 acts on ``RescaleAction(Pendulum-v1, -1, 1)``, i.e. in the same [-1, 1] policy units as ours (our
env scales to +-2 N m itself), so Gaussian noise and PPO's std mean the same thing on both sides.
Our seeds run vmapped in one compiled program (``bench/single_task.py``); SB3's run one after another.
Reported: final return of the deterministic policy, mean over ``--eval-episodes`` episodes per seed,
then mean +- std over seeds; wall-clock (ours: compile and run separately).

    python bench/validate_learners.py            # full: 5 seeds, the configs as they are
    python bench/validate_learners.py --quick    # smoke run, < 5 minutes: 2 seeds, short training
    python bench/validate_learners.py --algos td3 --seeds 5 --json out.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from single_task import Task, load, train_single  # noqa: E402

QUICK = {
    "td3": {"train.episodes": 8, "td3.learning_starts": 800, "td3.hidden": 64, "train.eval_every": 4},
    "ppo": {"train.episodes": 40, "ppo.hidden": 64, "train.eval_every": 20},
}


def load_cfg(algo: str, quick: bool, seeds: int) -> Task:
    task = load(ROOT / "bench" / "configs" / f"pendulum_{algo}.yaml")
    over = {"train.seeds": seeds, **(QUICK[algo] if quick else {})}
    return task.replace(**over)


def run_ours(task: Task, seeds: int) -> dict:
    t0 = time.perf_counter()
    s = train_single(task, seeds)
    s["wall_s"] = time.perf_counter() - t0
    s.pop("rows")
    return s


def _sb3_env(seed: int | None = None):
    import gymnasium as gym

    env = gym.wrappers.RescaleAction(gym.make("Pendulum-v1"), -1.0, 1.0)
    if seed is not None:
        env.reset(seed=seed)
    return env


def run_sb3(
    task: Task, algo: str, seeds: int, total_steps: int, eval_episodes: int, threads: int = 1
) -> dict:
    import torch
    from stable_baselines3 import PPO, TD3
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.noise import NormalActionNoise

    # One torch thread: faster than two for these small networks on a shared 2-core CPU (measured in
    # the --quick run: two threads made SB3 TD3 several times slower while other jobs were running).
    torch.set_num_threads(threads)
    cfg = task.cfg
    returns, t0 = [], time.perf_counter()
    for i in range(seeds):
        seed = cfg.train.seed + i
        if algo == "td3":
            t = cfg.td3
            if t.algo != "td3" or t.actor_lr != t.critic_lr:
                raise SystemExit("SB3's TD3 has one learning rate; the config must use td3 with equal lrs")
            model = TD3(
                "MlpPolicy", _sb3_env(seed), learning_rate=t.actor_lr, buffer_size=t.buffer_size,
                learning_starts=t.learning_starts, batch_size=t.batch_size, tau=t.tau, gamma=t.gamma,
                train_freq=(int(t.train_freq), t.train_freq_unit), gradient_steps=1,
                action_noise=NormalActionNoise(np.zeros(1), t.expl_noise * np.ones(1)),
                policy_delay=t.policy_delay, target_policy_noise=t.target_noise,
                target_noise_clip=t.target_noise_clip, policy_kwargs={"net_arch": [t.hidden] * t.layers},
                seed=seed, device="cpu",
            )
        else:
            p, e, n = cfg.ppo, cfg.train.num_envs, task.options.rollout_steps
            model = PPO(
                "MlpPolicy", make_vec_env(lambda: _sb3_env(), n_envs=e, seed=seed), learning_rate=p.lr,
                n_steps=n, batch_size=e * n // p.num_minibatches,
                n_epochs=p.epochs, gamma=p.gamma, gae_lambda=p.gae_lambda, clip_range=p.clip_eps,
                normalize_advantage=p.normalize_advantages, ent_coef=p.ent_coef, vf_coef=p.vf_coef,
                max_grad_norm=p.max_grad_norm, seed=seed, device="cpu",
                policy_kwargs={"activation_fn": torch.nn.ReLU, "log_std_init": 0.0,
                               "net_arch": {"pi": [p.hidden] * p.layers, "vf": [p.hidden] * p.layers}},
            )
        model.learn(total_timesteps=total_steps)
        mean, _ = evaluate_policy(model, _sb3_env(10_000 + seed), n_eval_episodes=eval_episodes,
                                  deterministic=True)
        returns.append(float(mean))
    return {"returns": returns, "wall_s": time.perf_counter() - t0, "threads": torch.get_num_threads()}


def _ver(p: str) -> str:
    try:
        return metadata.version(p)
    except metadata.PackageNotFoundError:
        return "-"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smoke run (< 5 min): 2 seeds, short training")
    ap.add_argument("--seeds", type=int, default=None, help="seeds per implementation (default 5; quick 2)")
    ap.add_argument("--algos", default="td3,ppo")
    ap.add_argument("--skip-sb3", action="store_true")
    ap.add_argument("--torch-threads", type=int, default=1)
    ap.add_argument("--json", type=Path, default=None, help="also write the results here")
    args = ap.parse_args(argv)
    seeds = args.seeds or (2 if args.quick else 5)
    results = []
    for algo in args.algos.split(","):
        task = load_cfg(algo, args.quick, seeds)
        cfg = task.cfg
        ours = run_ours(task, seeds)
        row = {"algo": algo, "ours": ours}
        print(f"[{algo}] ours: {ours['final_eval_return_mean']:.1f} +- {ours['final_eval_return_std']:.1f} "
              f"(compile {ours['compile_s']:.1f} s, run {ours['run_s']:.1f} s)", flush=True)
        if not args.skip_sb3:
            sb3 = run_sb3(task, algo, seeds, ours["env_steps_per_seed"], cfg.train.eval_goals, args.torch_threads)
            row["sb3"] = sb3
            print(f"[{algo}] sb3:  {np.mean(sb3['returns']):.1f} +- {np.std(sb3['returns']):.1f} "
                  f"({sb3['wall_s']:.1f} s)", flush=True)
        results.append(row)

    print()
    now = datetime.now(timezone.utc)
    print(f"Pendulum-v1, {seeds} seeds, env steps per seed as listed; {now:%Y-%m-%d %H:%M} UTC")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs; jax {_ver('jax')}, "
          f"stable-baselines3 {_ver('stable-baselines3')}, torch {_ver('torch')}")
    print("| algo | impl | env steps/seed | final return (mean ± std over seeds) | wall-clock, all seeds |")
    print("|---|---|---|---|---|")
    for r in results:
        o = r["ours"]
        print(f"| {r['algo']} | asp_jax (vmapped) | {o['env_steps_per_seed']} | "
              f"{o['final_eval_return_mean']:.1f} ± {o['final_eval_return_std']:.1f} | "
              f"{o['wall_s']:.1f} s (compile {o['compile_s']:.1f} s + run {o['run_s']:.1f} s) |")
        if "sb3" in r:
            s = r["sb3"]
            print(f"| {r['algo']} | SB3 (sequential, {s['threads']} torch threads) | "
                  f"{o['env_steps_per_seed']} | {np.mean(s['returns']):.1f} ± {np.std(s['returns']):.1f} | "
                  f"{s['wall_s']:.1f} s |")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Writes synthetic run directories in the trainer's layout, for tests of the readers (plots, summary).

Layout (the trainer's contract): ``config.yaml`` (resolved ``asp_jax.config.Config``), ``versions.json``,
``metrics.csv`` (one row per seed and evaluation, NaN where not applicable) in the columns the trainer
writes (``asp_jax.apps.runfiles.known_columns()``), and ``curriculum/goals_<first episode, 9 digits>.npz`` per
compiled chunk with ``episode`` [E], ``goal`` [S, E, D], ``success`` [S, E], ``from_alice`` [S, E].
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from asp_jax import config
from asp_jax.apps.runfiles import known_columns

# the trainer's own column list, so the fixture cannot drift from what it writes
COLUMNS = tuple(known_columns())


def write_run_dir(path: Path, *, name: str = "exp", env: str = "pointmass", dim: int = 2,
                  curriculum: str = "asp", seeds: int = 3, episodes: int = 3000, eval_every: int = 100,
                  chunk_episodes: int = 500, write_curriculum: bool = True, skill: float = 1.0,
                  rng: int = 0) -> Path:
    """A run whose success rises with episodes (``skill`` scales the rate); returns ``path``."""
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    r = np.random.default_rng(rng)
    data = {"name": name, "env": {"name": env, "dim": dim, "reward": "sparse"},
            "curriculum": {"name": curriculum, **({"asp": {"dynamic_window": True}} if curriculum == "asp" else {})},
            "train": {"seeds": seeds, "episodes": episodes, "eval_every": eval_every}}
    (path / "config.yaml").write_text(config.dump(config.from_dict(data)))
    (path / "versions.json").write_text(json.dumps({"numpy": np.__version__}))
    asp = curriculum == "asp"
    nan = math.nan
    with (path / "metrics.csv").open("w", newline="") as f:
        w = csv.writer(f)
        columns = COLUMNS
        w.writerow(columns)
        for s in range(seeds):
            steps = 0.0
            for k, ep in enumerate(range(eval_every, episodes + 1, eval_every)):
                p = 1 / (1 + math.exp(-(skill * ep / episodes * 8 - 4 + r.normal(0, 0.3))))
                steps += eval_every * (100 - 60 * p) * (1 + 0.05 * s)
                succ = float(np.clip(p + r.normal(0, 0.08), 0, 1))
                row = {
                    "seed": s, "episode": ep, "env_steps": int(steps), "wall_time": 2.0 * (k + 1),
                    "eval_success": round(succ, 2),
                    "train_success": float(np.clip(
                        0.3 + 0.6 * p + 0.1 * math.sin(k / 3 + s) + r.normal(0, 0.05), 0, 1)),
                    "alice_env_steps": int(steps * 0.4) if asp else nan,
                    "alice_ep_len": 10 + 30 * p + r.normal(0, 2) if asp else nan,
                    "bob_ep_len": 100 - 60 * p,
                    "alice_window": 15 + 40 * p if asp else nan,
                    "td3_critic_loss": r.random(), "td3_actor_loss": -r.random(), "td3_q": -p,
                    "ppo_loss": r.random() if asp else nan, "ppo_entropy": r.random() if asp else nan,
                    "goal_coverage": 0.2 + 0.6 * p if asp else nan,
                }
                w.writerow([row.get(c, nan) for c in columns])
    if write_curriculum:
        write_curriculum_chunks(path, env=env, dim=dim, seeds=seeds, episodes=episodes,
                                chunk_episodes=chunk_episodes, from_alice=asp, rng=rng)
    return path


def write_curriculum_chunks(path: Path, *, env: str, dim: int, seeds: int, episodes: int,
                            chunk_episodes: int, from_alice: bool, rng: int = 0) -> None:
    """Goals that spread outwards over training; success falls with distance and rises with time."""
    r = np.random.default_rng(rng + 1)
    d = 3 if env == "ur3e" else dim
    (path / "curriculum").mkdir(exist_ok=True)
    for start in range(0, episodes, chunk_episodes):
        ep = np.arange(start, min(start + chunk_episodes, episodes))
        t = ep / episodes  # [E]
        radius = (0.15 + 0.6 * t)[None, :, None]
        goal = r.normal(0, 1, (seeds, len(ep), d)) * radius
        if env == "ur3e":
            goal[..., 2] = np.abs(goal[..., 2]) + 0.1
        dist = np.linalg.norm(goal, axis=-1)  # [S, E]
        success = r.random(dist.shape) < np.clip(1.2 - dist + t, 0, 1)
        alice = np.full(success.shape, from_alice)
        if from_alice:
            alice[:, ::5] = False  # every 5th goal random, as with curriculum.asp.random_goal_every
        np.savez(path / "curriculum" / f"goals_{start:09d}.npz", episode=ep.astype(np.int32),
                 goal=goal.astype(np.float32), success=success, from_alice=alice)

"""The tiny point-mass config the trainer tests share: seconds to compile and run on 2 cores."""

from __future__ import annotations

from asp_jax import config as C

# The one wall-clock limit of the suite: a hang guard for tests that run subprocesses, far above what any
# of them takes on 2 loaded cores (the slowest, a two-process run, takes ~1 min quiet), so load cannot
# trip it; only a hang does.
HANG_GUARD_S = 1800

TINY = {
    "env": {"name": "pointmass", "dim": 1},
    "ppo": {"hidden": 16, "max_steps": 8, "epochs": 2},
    "td3": {"hidden": 16, "max_steps": 10, "batch_size": 16, "buffer_size": 500, "train_freq": 2,
            "train_freq_unit": "episode", "expl_noise": 0.2},
    "train": {"episodes": 16, "num_envs": 4, "eval_every": 8, "eval_goals": 5, "seeds": 2},
}

# the same with ASP and Alice's time reward (the sharding and sweep tests)
TINY_ASP = C.apply_overrides(TINY, {"curriculum.name": "asp", "curriculum.asp.alice_reward": "time"})

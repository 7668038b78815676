"""Run a trained policy outside JAX: ``asp_jax.policy.load(run_dir, seed=0).act(observation, goal)``.

``act`` takes a NumPy observation (and a goal for goal-conditioned envs) and returns the deterministic
action in policy units, [-1, 1] per dimension: what every env of this package takes, the JAX envs'
``step`` and the Gymnasium envs of ``asp_jax.gym`` alike (``asp_jax/UR3eReach-v0``:
``env.step(pi.act(obs["observation"], obs["desired_goal"]))``). Each env scales it to its own units in
one place; ``scale_action(pi.env, a)`` shows them (UR3e: joint-target deltas in radians, at most 3°;
point mass: displacement; Pendulum: torque).

For curriculum runs the policy is Bob's TD3 actor from the latest checkpoint; for single-task runs
(curriculum ``none``) it is the TD3 actor or the PPO mean from ``learner.msgpack``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from asp_jax import checkpoint
from asp_jax import config as C
from asp_jax.agents import ppo, td3
from asp_jax.errors import UserError


def scale_action(env, action):
    """Policy units [-1, 1] -> the env's physical units (the envs' own scaling, in one place each); the
    envs apply it themselves in ``step``, so this is for inspecting actions, never for feeding them back."""
    if hasattr(env, "scale_action"):
        return env.scale_action(action)
    return action * env.max_action


class Policy:
    def __init__(self, cfg: C.Config, env, act_fn, seed: int, step: int | None):
        self.cfg, self.env, self.seed, self.checkpoint_step = cfg, env, seed, step
        self._act = jax.jit(act_fn)
        self.goal_conditioned = cfg.curriculum.name != "none"

    def _input(self, observation, goal) -> jax.Array:
        obs = np.asarray(observation, np.float32)
        if obs.shape[-1:] != (self.env.obs_dim,):
            raise ValueError(f"observation must have trailing shape ({self.env.obs_dim},), got {obs.shape}")
        if self.goal_conditioned:
            if goal is None:
                raise ValueError(f"this policy is goal-conditioned: pass a goal of shape ({self.env.goal_dim},)")
            g = np.asarray(goal, np.float32)
            if g.shape[-1:] != (self.env.goal_dim,):
                raise ValueError(f"goal must have trailing shape ({self.env.goal_dim},), got {g.shape}")
            obs = np.concatenate([obs, np.broadcast_to(g, obs.shape[:-1] + g.shape[-1:])], -1)
        elif goal is not None:
            raise ValueError("this policy is not goal-conditioned: pass no goal")
        return jnp.asarray(obs)

    def act(self, observation, goal=None) -> np.ndarray:
        """The deterministic action in policy units [-1, 1] (what the envs' ``step`` takes)."""
        x = self._input(observation, goal)
        a = np.asarray(self._act(x.reshape(-1, x.shape[-1]))).reshape(x.shape[:-1] + (self.env.action_dim,))
        return np.clip(a, -1.0, 1.0)


def _seed_index(cfg: C.Config, seed: int, run_dir: Path) -> int:
    i = seed - cfg.train.seed
    if not 0 <= i < cfg.train.seeds:
        seeds = list(range(cfg.train.seed, cfg.train.seed + cfg.train.seeds))
        raise UserError(f"{run_dir}: no seed {seed} in this run; seeds: {seeds}")
    return i


def load_run_config(run_dir: Path) -> C.Config:
    path = Path(run_dir) / "config.yaml"
    if not path.is_file():
        raise UserError(f"{run_dir}: no config.yaml; is this a run directory written by 'asp-jax train'?")
    return C.load(path)


def restore_program_state(run_dir: Path) -> tuple[Any, Any, int]:
    """(Program, vmapped SeedState, checkpoint step) of a curriculum run's latest checkpoint."""
    from asp_jax.program import Program
    from asp_jax.train import seed_array

    run_dir = Path(run_dir)
    cfg = load_run_config(run_dir)
    prog = Program.build(cfg)
    like = jax.eval_shape(jax.vmap(prog.init), seed_array(cfg))
    try:
        # The episode total does not shape a checkpoint's state, and `train --resume DIR --episodes M` leaves
        # checkpoints written under the old total (all of them when it had no chunk left to run).
        state, meta = checkpoint.restore(run_dir, like, expect_config=C.to_dict(cfg), ignore=("train.episodes",))
    except (checkpoint.CheckpointMismatch, FileNotFoundError) as e:
        raise UserError(str(e)) from None
    return prog, state, int(meta["chunk"])


def load(run_dir: str | Path, seed: int = 0) -> Policy:
    """The deterministic policy of ``seed`` (a seed value of the run, as in ``metrics.csv``)."""
    run_dir = Path(run_dir)
    cfg = load_run_config(run_dir)
    i = _seed_index(cfg, seed, run_dir)
    if cfg.curriculum.name != "none":
        prog, state, step = restore_program_state(run_dir)
        bob = jax.tree.map(lambda x: x[i], state.bob)
        return Policy(cfg, prog.env, lambda o: td3.act(prog.bob_spec, bob, o), seed, step)

    from flax import serialization

    from asp_jax import train_single

    prog = train_single.build(cfg)
    path = run_dir / "learner.msgpack"
    try:
        blob = path.read_bytes()
    except OSError as e:
        raise UserError(f"{path}: cannot read the trained learner: {e.strerror or e}") from None
    like = jax.vmap(prog.init)(jnp.arange(cfg.train.seeds, dtype=jnp.int32) + cfg.train.seed).learner
    learner = jax.tree.map(lambda x: x[i], serialization.from_bytes(like, blob))
    if cfg.train.agent == "td3":
        fn = lambda o: td3.act(prog.spec, learner, o)
    else:
        fn = lambda o: ppo.act(prog.spec, learner, o)[0]
    return Policy(cfg, prog.env, fn, seed, None)

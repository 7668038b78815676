"""Run a trained policy outside JAX: ``asp_jax.apps.policy.load(run_dir, seed=0).act(observation, goal)``.

``act`` takes a NumPy observation (and a goal for goal-conditioned envs) and returns the deterministic
action in policy units, [-1, 1] per dimension: what every env of this package takes, the JAX envs'
``step`` and the Gymnasium envs of ``asp_jax.apps.gym`` alike (``asp_jax/UR3eReach-v0``:
``env.step(pi.act(obs["observation"], obs["desired_goal"]))``). Each env scales it to its own units in
one place; ``scale_action(pi.env, a)`` shows them (UR3e: joint-target deltas in radians, at most 3°;
point mass: displacement; Pendulum: torque).

The policy is Bob's TD3 actor from the run's latest checkpoint (``asp_jax.train.restore``).
"""

from __future__ import annotations

from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from asp_jax import rundir, train
from asp_jax.agents import td3


def scale_action(env, action):
    """Policy units [-1, 1] -> the env's physical units (the envs' own scaling, in one place each); the
    envs apply it themselves in ``step``, so this is for inspecting actions, never for feeding them back."""
    if hasattr(env, "scale_action"):
        return env.scale_action(action)
    return action * env.max_action


class Policy:
    """Bob's deterministic policy on ``observation || goal``, NumPy in and out."""

    def __init__(self, env, act_fn, seed: int, step: int | None):
        self.env, self.seed, self.checkpoint_step = env, seed, step
        self._act = jax.jit(act_fn)

    def _input(self, observation, goal) -> jax.Array:
        obs = np.asarray(observation, np.float32)
        if obs.shape[-1:] != (self.env.obs_dim,):
            raise ValueError(f"observation must have trailing shape ({self.env.obs_dim},), got {obs.shape}")
        if goal is None:
            raise ValueError(f"this policy is goal-conditioned: pass a goal of shape ({self.env.goal_dim},)")
        g = np.asarray(goal, np.float32)
        if g.shape[-1:] != (self.env.goal_dim,):
            raise ValueError(f"goal must have trailing shape ({self.env.goal_dim},), got {g.shape}")
        return jnp.asarray(np.concatenate([obs, np.broadcast_to(g, obs.shape[:-1] + g.shape[-1:])], -1))

    def act(self, observation, goal=None) -> np.ndarray:
        """The deterministic action in policy units [-1, 1] (what the envs' ``step`` takes)."""
        x = self._input(observation, goal)
        a = np.asarray(self._act(x.reshape(-1, x.shape[-1]))).reshape(x.shape[:-1] + (self.env.action_dim,))
        return np.clip(a, -1.0, 1.0)


def load(run_dir: str | Path, seed: int = 0) -> Policy:
    """The deterministic policy of ``seed`` (a seed value of the run, as in ``metrics.csv``)."""
    run_dir = Path(run_dir)
    i = rundir.seed_index(rundir.read_config(run_dir), seed, run_dir)
    prog, state, step = train.restore(run_dir)
    bob = jax.tree.map(lambda x: x[i], state.bob)
    return Policy(prog.env, lambda o: td3.act(prog.bob_spec, bob, o), seed, step)

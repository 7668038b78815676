"""The goal-env protocol shared by every environment (SPEC §1).

Every env is a Brax ``Env`` (``reset``/``step`` over ``brax.envs.base.State``) with goal-conditioned
methods on top, so Brax's trainers and wrappers run on it unchanged while the curricula get what they
need:

- ``reset(key, init=None, goal=None) -> State``: ``init`` is the env's initial-state vector (what
  ``sample_init``/``home_init`` return), ``goal`` a point of the goal space; ``None`` means "as the env is
  configured" (its init mode, its goal sampler).
- ``step(state, action) -> State``: ``action`` in the policy's units [-1, 1]^action_dim, scaled to the
  env's units in one place (``scale_action``); NaNs are replaced by 0 and the state is flagged done.
- ``achieved_goal(state)``, ``compute_reward(achieved, desired)`` (broadcasts over leading axes; used by
  HER), ``is_success(achieved, desired)``, ``sample_goal(key)``, ``sample_init(key)``, ``home_init()``.

``State.obs`` is the observation *without* the goal; ``State.info`` holds ``goal``, ``achieved``,
``success`` (goal reached this step) and ``nan`` (the step produced a NaN and ended the episode).
``State.done`` is termination (success or NaN), never a time limit: time limits belong to the learner
(Alice and Bob have different ones) and are truncations, bootstrapped through.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import jax
import jax.numpy as jnp
from brax.envs.base import Env, State

__all__ = ["SUBSPACE_COLUMNS", "GoalEnv", "GoalSizes", "JaxEnv", "State", "flag_nan", "sanitize_action",
           "subspace_success"]


class GoalSizes:
    """Brax's ``observation_size`` / ``action_size`` from a goal env's ``obs_dim`` and ``action_dim`` (a mixin
    before the Brax base class: ``JaxEnv`` and the UR3e's ``PipelineEnv``)."""

    @property
    def observation_size(self) -> int:
        return self.obs_dim

    @property
    def action_size(self) -> int:
        return self.action_dim


class JaxEnv(GoalSizes, Env):
    """A Brax ``Env`` stepped in plain JAX (no physics pipeline), its sizes from ``obs_dim`` and ``action_dim``."""

    @property
    def backend(self) -> str:
        return "jax"


@runtime_checkable
class GoalEnv(Protocol):
    obs_dim: int
    goal_dim: int
    action_dim: int
    init_dim: int

    def reset(self, key: jax.Array, init: jax.Array | None = None, goal: jax.Array | None = None) -> State: ...

    def step(self, state: State, action: jax.Array) -> State: ...

    def achieved_goal(self, state: State) -> jax.Array: ...

    def compute_reward(self, achieved: jax.Array, desired: jax.Array) -> jax.Array: ...

    def is_success(self, achieved: jax.Array, desired: jax.Array) -> jax.Array: ...

    def sample_goal(self, key: jax.Array) -> jax.Array: ...

    def sample_init(self, key: jax.Array) -> jax.Array: ...

    def home_init(self) -> jax.Array: ...


def sanitize_action(action: jax.Array, action_dim: int) -> tuple[jax.Array, jax.Array]:
    """Checks the shape at trace time, clips to [-1, 1] and zeroes NaNs. Returns (action, had_nan)."""
    if action.shape[-1:] != (action_dim,):
        raise ValueError(f"action must have trailing shape ({action_dim},), got {action.shape}")
    bad = jnp.any(~jnp.isfinite(action))
    action = jnp.clip(jnp.nan_to_num(action, nan=0.0, posinf=1.0, neginf=-1.0), -1.0, 1.0)
    return action, bad


def flag_nan(obs: jax.Array) -> jax.Array:
    """True where an observation is no longer finite (diverged physics): the episode must end."""
    return jnp.any(~jnp.isfinite(obs))


SUBSPACE_COLUMNS = ("success_hard", "success_easy")


def subspace_success(hard: jax.Array, success: jax.Array) -> dict:
    """Success rates on the hard goals and on the others (``hard``, ``success``: [N] bools): the
    ``eval_metrics`` of a task with a hard subspace (metrics.csv: ``eval_success_hard``/``eval_success_easy``)."""
    rate = lambda m: jnp.sum(success & m) / jnp.maximum(jnp.sum(m), 1)
    return {"success_hard": rate(hard), "success_easy": rate(~hard)}

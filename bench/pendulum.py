"""Pendulum with the dynamics of Gymnasium's ``Pendulum-v1`` (thesis §5.3, SPEC §1c), in pure JAX.

API: ``Pendulum(g=10.0)``, a Brax ``Env``: ``reset(key, init=None) -> State``, ``step(state, action)``.
Not goal-conditioned: it has no goal methods (``achieved_goal``, ``compute_reward``, ...), so it is
not a ``GoalEnv``; ``reset`` refuses a goal. ``init`` is the physical state ``[theta, thetadot]``
(default: uniform in [-pi, pi] x [-1, 1], as Gymnasium); ``sample_init`` / ``home_init`` (hanging
down at rest) exist for the trainers. The 200-step time limit is the learner's ``max_steps``
(a truncation), never ``done``.

- Observation ``[cos theta, sin theta, thetadot]``; action ``[-1, 1]``, scaled to a torque in
  [-2, 2] here and only here (``MAX_TORQUE``).
- Reward ``-(angle_normalize(theta)^2 + 0.1 thetadot^2 + 0.001 u^2)`` of the state *before* the step.
- thetadot' = clip(thetadot + (3g/2l sin theta + 3/(m l^2) u) dt, -8, 8); theta' = theta + thetadot' dt.
Gymnasium integrates in float64, we in float32 (``tests/test_pendulum.py`` compares both).
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp

from asp_jax.envs.base import JaxEnv, State, flag_nan, sanitize_action

MAX_SPEED = 8.0
MAX_TORQUE = 2.0
DT = 0.05
MASS = 1.0
LENGTH = 1.0
EPISODE_STEPS = 200  # Gymnasium's TimeLimit for Pendulum-v1


def angle_normalize(x: jax.Array) -> jax.Array:
    return ((x + math.pi) % (2 * math.pi)) - math.pi


class Pendulum(JaxEnv):
    obs_dim = 3
    action_dim = 1
    init_dim = 2

    def __init__(self, g: float = 10.0):
        self.g = float(g)
        self.max_action = MAX_TORQUE

    def sample_init(self, key: jax.Array) -> jax.Array:
        high = jnp.array([math.pi, 1.0], jnp.float32)
        return jax.random.uniform(key, (2,), minval=-high, maxval=high)

    def home_init(self) -> jax.Array:
        return jnp.array([math.pi, 0.0], jnp.float32)

    def reset(self, key: jax.Array, init: jax.Array | None = None, goal: jax.Array | None = None) -> State:
        if goal is not None:
            raise ValueError("pendulum is not goal-conditioned: reset() takes no goal")
        phys = self.sample_init(key) if init is None else jnp.asarray(init, jnp.float32).reshape(2)
        return self._state(phys, jnp.float32(0.0), jnp.bool_(False))

    def step(self, state: State, action: jax.Array) -> State:
        action, bad = sanitize_action(jnp.asarray(action, jnp.float32), self.action_dim)
        u = MAX_TORQUE * action[0]
        th, thdot = state.info["phys"][0], state.info["phys"][1]
        cost = angle_normalize(th) ** 2 + 0.1 * thdot**2 + 0.001 * u**2
        new_thdot = thdot + (3.0 * self.g / (2.0 * LENGTH) * jnp.sin(th) + 3.0 / (MASS * LENGTH**2) * u) * DT
        new_thdot = jnp.clip(new_thdot, -MAX_SPEED, MAX_SPEED)
        new_th = th + new_thdot * DT
        return self._state(jnp.stack([new_th, new_thdot]), -cost, bad)

    def _state(self, phys: jax.Array, reward: jax.Array, bad: jax.Array) -> State:
        obs = jnp.stack([jnp.cos(phys[0]), jnp.sin(phys[0]), phys[1]])
        nan = bad | flag_nan(obs)
        phys = jnp.where(nan, self.home_init(), phys)
        obs = jnp.where(nan, jnp.stack([jnp.cos(phys[0]), jnp.sin(phys[0]), phys[1]]), obs)
        reward = jnp.where(nan, 0.0, reward).astype(jnp.float32)
        info = {"phys": phys, "nan": nan}
        return State(pipeline_state=None, obs=obs, reward=reward, done=nan, metrics={}, info=info)


__all__ = ["EPISODE_STEPS", "MAX_TORQUE", "Pendulum", "angle_normalize"]

"""Point mass in N = 1 or 2 dimensions (thesis §4.1.2, SPEC §1b).

State in [-1.5, 1.5]^N, action in [-0.05, 0.05]^N (the policy's [-1, 1] scaled by 0.05),
s' = clip(s + a). The goal is a point of the state space, reached within 0.05 (the episode then
terminates). Binary reward: 1 if reached, else 0. Initial state: the origin (``home``) or uniform over
the state space (``random``). Goals are uniform over the state space.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from asp_jax.envs.base import JaxEnv, State, flag_nan, sanitize_action

BOUND = 1.5
MAX_ACTION = 0.05


class PointMass(JaxEnv):
    def __init__(self, dim: int = 2, init: str = "home", success_radius: float = 0.05, reward: str = "sparse"):
        if dim not in (1, 2):
            raise ValueError(f"pointmass dim must be 1 or 2, got {dim}")
        if init not in ("home", "origin", "random"):
            raise ValueError(f"pointmass init must be 'home' (origin) or 'random', got {init!r}")
        if reward != "sparse":
            raise ValueError(f"pointmass has only the sparse reward, got {reward!r}")
        self.dim = dim
        self.init = "home" if init == "origin" else init
        self.success_radius = float(success_radius)
        self.obs_dim = self.goal_dim = self.action_dim = self.init_dim = dim
        self.max_action = MAX_ACTION

    def reset(self, key: jax.Array, init: jax.Array | None = None, goal: jax.Array | None = None) -> State:
        k_init, k_goal = jax.random.split(key)
        if init is None:
            init = self.sample_init(k_init) if self.init == "random" else self.home_init()
        if goal is None:
            goal = self.sample_goal(k_goal)
        pos = jnp.clip(jnp.asarray(init, jnp.float32).reshape(self.dim), -BOUND, BOUND)
        goal = jnp.asarray(goal, jnp.float32).reshape(self.dim)
        return self._state(pos, goal, jnp.bool_(False))

    def scale_action(self, action: jax.Array) -> jax.Array:
        """Policy units [-1, 1] -> displacement."""
        return self.max_action * jnp.clip(action, -1.0, 1.0)

    def step(self, state: State, action: jax.Array) -> State:
        action, bad = sanitize_action(jnp.asarray(action, jnp.float32), self.action_dim)
        pos = jnp.clip(state.obs + self.scale_action(action), -BOUND, BOUND)
        return self._state(pos, state.info["goal"], bad)

    def _state(self, pos: jax.Array, goal: jax.Array, bad: jax.Array) -> State:
        nan = bad | flag_nan(pos)
        pos = jnp.where(nan, jnp.zeros_like(pos), pos)
        success = self.is_success(pos, goal) & ~nan
        reward = self.compute_reward(pos, goal)
        info = {"goal": goal, "achieved": pos, "success": success, "nan": nan}
        # float32 done, as Brax's wrappers and trainers need (the bool flags are in info)
        done = (success | nan).astype(jnp.float32)
        return State(pipeline_state=None, obs=pos, reward=reward, done=done, metrics={}, info=info)

    # -- goal-env protocol ------------------------------------------------------------------------
    def achieved_goal(self, state: State) -> jax.Array:
        return state.obs

    def is_success(self, achieved: jax.Array, desired: jax.Array) -> jax.Array:
        return jnp.linalg.norm(achieved - desired, axis=-1) < self.success_radius

    def compute_reward(self, achieved: jax.Array, desired: jax.Array) -> jax.Array:
        return self.is_success(achieved, desired).astype(jnp.float32)

    def sample_goal(self, key: jax.Array) -> jax.Array:
        return jax.random.uniform(key, (self.dim,), minval=-BOUND, maxval=BOUND)

    def sample_init(self, key: jax.Array) -> jax.Array:
        return jax.random.uniform(key, (self.dim,), minval=-BOUND, maxval=BOUND)

    def home_init(self) -> jax.Array:
        return jnp.zeros((self.dim,), jnp.float32)

"""The point-mass U-maze in JAX (issue 40 (c)); the task is ``asp_jax.envs.maze_task`` (shared with the
Gymnasium twin ``asp_jax.apps.gym.PointMazeEnv``). Sparse reward, success terminates, as the point mass.

Evaluation: ``evaluation_goals(n)`` is the task's fixed set (the trainer's evaluation and ``asp-jax eval``
use it in place of random target goals), and ``eval_metrics`` adds success on its hard and easy goals
(``eval_success_hard``, ``eval_success_easy`` in metrics.csv).
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from asp_jax.envs import maze_task as task
from asp_jax.envs.base import SUBSPACE_COLUMNS, JaxEnv, State, flag_nan, sanitize_action, subspace_success


class PointMaze(JaxEnv):
    obs_dim = goal_dim = action_dim = init_dim = 2
    eval_columns = SUBSPACE_COLUMNS  # eval_metrics' names (metrics.csv: eval_<name>)

    def __init__(self, init: str = "home", reward: str = "sparse", success_radius: float = task.SUCCESS_RADIUS):
        if init not in ("home", "random"):
            raise ValueError(f"maze init must be 'home' or 'random', got {init!r}")
        if reward != "sparse":
            raise ValueError(f"maze has only the sparse reward, got {reward!r}")
        self.init = init
        self.success_radius = float(success_radius)

    def reset(self, key: jax.Array, init: jax.Array | None = None, goal: jax.Array | None = None) -> State:
        k_init, k_goal = jax.random.split(key)
        if init is None:
            init = self.sample_init(k_init) if self.init == "random" else self.home_init()
        goal = self.sample_goal(k_goal) if goal is None else jnp.asarray(goal, jnp.float32).reshape(2)
        return self._state(jnp.asarray(init, jnp.float32).reshape(2), goal, jnp.bool_(False))

    def step(self, state: State, action: jax.Array) -> State:
        action, bad = sanitize_action(jnp.asarray(action, jnp.float32), self.action_dim)
        return self._state(task.move(state.obs, action), state.info["goal"], bad)

    def _state(self, pos: jax.Array, goal: jax.Array, bad: jax.Array) -> State:
        nonfinite = flag_nan(pos)
        nan = bad | nonfinite  # a bad action moved as sanitised (as the Gymnasium twin), and ends the episode
        pos = jnp.where(nonfinite, jnp.asarray(task.HOME), pos)
        success = self.is_success(pos, goal) & ~nan
        info = {"goal": goal, "achieved": pos, "success": success, "nan": nan}
        done = (success | nan).astype(jnp.float32)
        return State(pipeline_state=None, obs=pos, reward=self.compute_reward(pos, goal), done=done, metrics={},
                     info=info)

    def achieved_goal(self, state: State) -> jax.Array:
        return state.obs

    def is_success(self, achieved: jax.Array, desired: jax.Array) -> jax.Array:
        return task.is_success(achieved, desired, self.success_radius)

    def compute_reward(self, achieved: jax.Array, desired: jax.Array) -> jax.Array:
        return self.is_success(achieved, desired).astype(jnp.float32)

    def sample_goal(self, key: jax.Array) -> jax.Array:
        return task.from_unit(jax.random.uniform(key, (3,)))

    def sample_init(self, key: jax.Array) -> jax.Array:
        return task.from_unit(jax.random.uniform(key, (3,)))

    def home_init(self) -> jax.Array:
        return jnp.asarray(task.HOME)

    def evaluation_goals(self, n: int) -> jax.Array:
        return jnp.asarray(task.evaluation_goals(n))

    def eval_metrics(self, goals: jax.Array, success: jax.Array) -> dict:
        return subspace_success(task.is_hard(goals), success)

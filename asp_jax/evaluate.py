"""Evaluation of Bob (thesis §7.1): success rate over goals from the target goal space, from the home pose,
deterministic policy.

``evaluate_bob`` is pure JAX and runs inside the compiled training program. Its goals come from
``eval_key(seed, index)``, so the trainer's evaluation ``index`` can be reproduced from a checkpoint
(``asp-jax eval``, ``asp_jax.apps.eval_cmd``, does, and its test checks it).
"""

from __future__ import annotations

from collections.abc import Callable

import jax
import jax.numpy as jnp

from asp_jax.rollout import bob_episode

EVAL_STREAM = 0x5EED


def eval_key(seed: jax.Array | int, index: jax.Array | int) -> jax.Array:
    """The key of evaluation ``index`` of the run with ``seed``: independent of training randomness."""
    return jax.random.fold_in(jax.random.fold_in(jax.random.PRNGKey(seed), EVAL_STREAM), index)


def fixed_goals(env, n: int):
    """The env's fixed evaluation goals [n, goal_dim] (``evaluation_goals``), or None where it has none."""
    return env.evaluation_goals(n) if hasattr(env, "evaluation_goals") else None


def evaluate_bob(
    env, policy: Callable[[jax.Array], jax.Array], key: jax.Array, n_goals: int, horizon: int,
    init: str = "home",
) -> dict[str, jax.Array]:
    """Success rate, mean time to goal (over successes), mean final distance and mean action change on
    ``n_goals`` goals. ``action_change`` is the mean over episodes of the mean ``||a_t - a_{t-1}||_2``
    between consecutive actions of one episode, in policy units ([-1, 1] per dimension, so at most
    ``2 sqrt(action_dim)``): how shaky Bob's motion is (thesis §7.3.2 on BC). NaN if no episode took two
    steps. An env with ``eval_metrics(goals [N, goal_dim], success [N]) -> {name: scalar}`` adds its own
    (e.g. success on a harder part of the goal space), written to metrics.csv as ``eval_<name>``; one with
    ``evaluation_goals(n) -> [n, goal_dim]`` (or None) is evaluated on those goals instead of random target goals."""
    k_goal, k_init, k_reset = jax.random.split(key, 3)
    goals = fixed_goals(env, n_goals)  # the task's fixed set (the maze's, stratified by subspace), if any
    if goals is None:
        goals = jax.vmap(env.sample_goal)(jax.random.split(k_goal, n_goals))
    if init == "home":
        inits = jnp.broadcast_to(env.home_init(), (n_goals, env.init_dim))
    elif init == "random":
        inits = jax.vmap(env.sample_init)(jax.random.split(k_init, n_goals))
    else:
        raise ValueError(f"init must be 'home' or 'random', got {init!r}")
    act = lambda obs_goal, _k: policy(obs_goal)

    def one(k, init_q, goal):
        s0 = env.reset(k, init=init_q, goal=goal)
        traj, res, _ = bob_episode(env, act, s0, goal, horizon, k)
        pair = traj.mask[1:] & traj.mask[:-1]  # consecutive steps both taken
        change = jnp.linalg.norm(traj.action[1:] - traj.action[:-1], axis=-1)
        n_pairs = jnp.sum(pair)
        return res, jnp.sum(jnp.where(pair, change, 0.0)), n_pairs

    res, change_sum, n_pairs = jax.vmap(one)(jax.random.split(k_reset, n_goals), inits, goals)
    per_episode = jnp.where(n_pairs > 0, change_sum / jnp.maximum(n_pairs, 1), jnp.nan)
    succ = res.success.astype(jnp.float32)
    n_succ = jnp.sum(succ)
    return {
        "success": jnp.mean(succ),
        "time_to_goal": jnp.where(n_succ > 0, jnp.sum(res.length * succ) / jnp.maximum(n_succ, 1), jnp.nan),
        "final_distance": jnp.mean(res.final_distance),
        "action_change": jnp.nanmean(per_episode),  # NaN when no episode took two steps
        "goals": goals,
        "goal_success": res.success,
        "env": env.eval_metrics(goals, res.success) if hasattr(env, "eval_metrics") else {},
    }

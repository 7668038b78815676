"""Bob's goal-conditioned episode as a fixed-length masked scan (thesis Algorithm 3), and its rows in his
replay (``bob_example``, ``bob_rows``).

Bob acts on ``s || g`` from a given initial env state until he reaches ``g`` or his time limit
``T`` (static). Steps after the episode ended are still computed (static shapes) but masked out and the
env state is frozen, so ``final`` is the state at the end of the episode.

Shapes: a trajectory is ``[T, ...]`` per episode; under ``vmap`` over slots it becomes ``[B, T, ...]``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import jax
import jax.numpy as jnp
from flax import struct


@struct.dataclass
class BobTrajectory:
    obs: jax.Array  # [T, obs_dim]   observation before the step (no goal)
    action: jax.Array  # [T, act_dim]   policy units [-1, 1]
    reward: jax.Array  # [T]
    next_obs: jax.Array  # [T, obs_dim]
    terminal: jax.Array  # [T]  goal reached (or NaN) at this step: no bootstrap
    achieved_next: jax.Array  # [T, goal_dim]  achieved goal after the step (HER)
    mask: jax.Array  # [T]  step belongs to the episode


@struct.dataclass
class EpisodeResult:
    success: jax.Array  # []  goal reached within the limit (including at reset)
    length: jax.Array  # []  t_B: steps taken
    final_distance: jax.Array  # []
    final_achieved: jax.Array  # [goal_dim]


def select(pred: jax.Array, a: Any, b: Any) -> Any:
    """``a`` where ``pred`` else ``b``, leaf by leaf (pred is a scalar)."""
    return jax.tree.map(lambda x, y: jnp.where(pred, x, y), a, b)


def bob_episode(
    env,
    act: Callable[[jax.Array, jax.Array], jax.Array],
    state0,
    goal: jax.Array,
    horizon: int,
    key: jax.Array,
) -> tuple[BobTrajectory, EpisodeResult, Any]:
    """Runs one episode. ``act(obs_goal, key) -> action`` is Bob's (noisy or deterministic) policy;
    ``state0`` was reset with ``goal``. Returns the trajectory, its result and the final env state."""
    done0 = state0.done.astype(bool)  # Alice's goal may already hold at s0 (she stopped at once)

    def body(carry, k):
        s, done = carry
        obs = s.obs
        a = act(jnp.concatenate([obs, goal]), k)
        s1 = env.step(s, a)
        live = ~done
        success = s1.info["success"]
        terminal = s1.done.astype(bool)
        step = BobTrajectory(
            obs=obs,
            action=a,
            reward=s1.reward,
            next_obs=s1.obs,
            terminal=terminal,
            achieved_next=env.achieved_goal(s1),
            mask=live & ~s1.info["nan"],  # a diverged step is not stored
        )
        s_next = select(live, s1, s)
        done_next = done | terminal
        return (s_next, done_next), (step, live & success)

    (final, _), (traj, succ) = jax.lax.scan(body, (state0, done0), jax.random.split(key, horizon))
    achieved = env.achieved_goal(final)
    result = EpisodeResult(
        success=state0.info["success"] | jnp.any(succ),
        length=jnp.sum(traj.mask.astype(jnp.int32)),
        final_distance=jnp.linalg.norm(achieved - goal),
        final_achieved=achieved,
    )
    return traj, result, final


def bob_example(env) -> dict:
    """One row of Bob's replay: raw obs and goal kept apart so HER can swap the goal."""
    f = jnp.float32
    return {
        "obs": jnp.zeros(env.obs_dim, f), "action": jnp.zeros(env.action_dim, f), "reward": jnp.zeros((), f),
        "next_obs": jnp.zeros(env.obs_dim, f), "terminal": jnp.zeros((), bool),
        "goal": jnp.zeros(env.goal_dim, f), "achieved_next": jnp.zeros(env.goal_dim, f),
        "ep_t": jnp.zeros((), jnp.int32), "ep_len": jnp.zeros((), jnp.int32),
    }


def bob_rows(traj: BobTrajectory, res: EpisodeResult, goals: jax.Array) -> dict:
    """Bob's [B, T] episodes in the layout of ``bob_example``."""
    shape = traj.mask.shape
    return {
        "obs": traj.obs, "action": traj.action, "reward": traj.reward, "next_obs": traj.next_obs,
        "terminal": traj.terminal, "goal": jnp.broadcast_to(goals[:, None], traj.achieved_next.shape),
        "achieved_next": traj.achieved_next,
        "ep_t": jnp.broadcast_to(jnp.arange(shape[-1], dtype=jnp.int32), shape),
        "ep_len": jnp.broadcast_to(res.length[:, None], shape),
    }

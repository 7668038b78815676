"""Hindsight experience replay (Andrychowicz et al. 2017; thesis §7.3.3, Table 7.2).

Relabelling happens at sample time inside the compiled program, as Stable-Baselines3 does: of a
minibatch of ``n`` stored transitions, a fraction ``k / (k + 1)`` gets its goal replaced by an achieved
goal of the same episode, and reward and termination are recomputed with the env's
``compute_reward`` / ``is_success``.

Strategies: ``future`` (a uniformly chosen step at or after the transition, as SB3), ``final`` (the
episode's last step), ``episode`` (any step of the episode).

Episode bookkeeping: Bob's replay stores each episode's valid steps contiguously and in order (see
``asp_jax.replay``), with ``ep_t`` (step index within the episode) and ``ep_len``. Step ``j`` of the
episode that holds row ``p`` is then row ``p - ep_t + j (mod capacity)``. A row still in the buffer has
every later row of its episode in the buffer too (rows are overwritten oldest first), so ``future`` and
``final`` never read an overwritten row; ``episode`` may, for the oldest episode only.

n-step returns (``td3.n_step`` = n > 1, issue 42): each row also carries its episode's next n steps
(``with_n_step``): their rewards and terminations for the row's goal (recomputed where it was relabelled),
``n_alive`` (step j counts: still in the episode and no termination before it) and, as ``next_obs``, the
observation after the last counted step; Bob's critic sums gamma^j r_j and bootstraps with gamma^steps
(``agents.td3.td_target``), so the return stays correct under relabelling and stops at a success.

The HER teacher (``asp_jax.curricula.her``) is random goals with every minibatch relabelled here;
``curriculum.hindsight`` relabels (with ``curriculum.her``) the minibatches of the other teachers the same way
(``curricula.base.Teacher.minibatch``).
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from asp_jax import replay


def relabel_offsets(key: jax.Array, ep_t: jax.Array, ep_len: jax.Array, strategy: str) -> jax.Array:
    """Row offsets (relative to each sampled row) of the step whose achieved goal becomes the new goal."""
    u = jax.random.uniform(key, ep_t.shape)
    if strategy == "future":
        span = ep_len - ep_t  # steps t .. len-1
        return jnp.minimum((u * span).astype(jnp.int32), span - 1)
    if strategy == "final":
        return ep_len - 1 - ep_t
    if strategy == "episode":
        return jnp.minimum((u * ep_len).astype(jnp.int32), ep_len - 1) - ep_t
    raise ValueError(f"unknown HER strategy {strategy!r}")


def sample(env, buffer, key: jax.Array, n: int, k: int, strategy: str = "future",
           terminal: str = "success") -> dict:
    """A minibatch of ``n`` uniformly drawn Bob transitions with HER relabelling (``relabelled``)."""
    k_idx, k_relabel = jax.random.split(key)
    return relabelled(env, buffer, replay.sample_indices(buffer, k_idx, n), k_relabel, k, strategy, terminal)


def relabelled(env, buffer, idx: jax.Array, key: jax.Array, k: int, strategy: str = "future",
               terminal: str = "success") -> dict:
    """Rows ``idx`` of Bob's replay, a share ``k / (k + 1)`` relabelled; the dict layout of Bob's replay.
    ``terminal``: ``success`` ends a relabelled transition where it reaches its new goal; ``stored`` keeps
    the stored termination (SB3's ``HerReplayBuffer`` recomputes the reward only)."""
    k_relabel, k_off = jax.random.split(key)
    tr = replay.gather(buffer, idx)
    future = (idx + relabel_offsets(k_off, tr["ep_t"], tr["ep_len"], strategy)) % buffer.capacity
    new_goal = replay.gather(buffer, future)["achieved_next"]
    relabel = jax.random.uniform(k_relabel, idx.shape) < k / (k + 1.0)
    goal = jnp.where(relabel[:, None], new_goal, tr["goal"])
    return relabel_batch(env, tr, goal, terminal) | {"relabelled": relabel}


def relabel_batch(env, tr: dict, goal: jax.Array, terminal: str = "success") -> dict:
    """``tr`` with ``goal`` and the env's reward for it; termination recomputed (``success``) or as stored."""
    if terminal not in ("success", "stored"):
        raise ValueError(f"unknown HER terminal handling {terminal!r}")
    done = env.is_success(tr["achieved_next"], goal) if terminal == "success" else tr["terminal"]
    return tr | {"goal": goal, "reward": env.compute_reward(tr["achieved_next"], goal), "terminal": done}


def with_n_step(env, buffer, idx: jax.Array, rows: dict, n: int, recompute: bool, terminal: str = "success") -> dict:
    """``rows`` (rows ``idx`` of Bob's replay, maybe relabelled) with their next ``n`` steps of the same
    episode for each row's goal: ``n_rewards`` and ``n_alive`` [batch, n], ``next_obs`` after the last
    counted step, ``terminal`` where a counted step terminates. ``recompute``: rewards and terminations
    for the row's goal by the env (``terminal`` as in ``relabel_batch``), else as stored (no relabelling)."""
    j = jnp.arange(n)
    later = replay.gather(buffer, (idx[:, None] + j[None]) % buffer.capacity)  # [batch, n, ...]
    in_episode = rows["ep_t"][:, None] + j[None] < rows["ep_len"][:, None]
    if recompute:
        goal = jnp.broadcast_to(rows["goal"][:, None], later["achieved_next"].shape)
        reward = env.compute_reward(later["achieved_next"], goal)
        done = env.is_success(later["achieved_next"], goal) if terminal == "success" else later["terminal"]
    else:
        reward, done = later["reward"], later["terminal"]
    done = done.astype(bool) & in_episode
    ended_before = jnp.cumsum(done, axis=1) - done > 0
    alive = in_episode & ~ended_before
    last = jnp.sum(alive, axis=1) - 1
    next_obs = jnp.take_along_axis(later["next_obs"], last[:, None, None], axis=1)[:, 0]
    return rows | {"n_rewards": reward.astype(jnp.float32), "n_alive": alive, "next_obs": next_obs,
                   "terminal": jnp.any(alive & done, axis=1)}


def minibatch(her, env, buffer, idx: jax.Array, key: jax.Array, n_step: int = 1, relabel: bool = True) -> dict:
    """Rows ``idx`` of Bob's replay for one update, relabelled (``relabel``) with the ``curriculum.her``
    config ``her``'s ``k``, ``strategy`` and ``terminal``; with ``n_step`` > 1 their n-step returns."""
    recompute = relabel and her.k > 0
    rows = relabelled(env, buffer, idx, key, her.k, her.strategy, her.terminal) if recompute else \
        replay.gather(buffer, idx)
    if n_step > 1:
        rows = with_n_step(env, buffer, idx, rows, n_step, recompute, her.terminal)
    return rows

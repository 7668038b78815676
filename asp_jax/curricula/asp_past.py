"""ASP against past opponents (the thesis's §7.4.1 proposal, after the 20 % of past versions in OpenAI's
self-play that the thesis cites; issue 40): ASP (``curricula.asp``, whose options this section also
holds) with a pool of ``pool_size`` snapshots of Alice and of Bob's actor, one taken every
``snapshot_every`` iterations (the oldest replaced).

- **Bob trains on past Alices' goals:** each slot, with probability ``past_alice_share``, is played by a
  snapshot of Alice drawn uniformly from the pool. Her goal trains Bob as any; her trajectory is not the
  current Alice's, so it is left out of Alice's update, her window and BC (``from_alice`` false, as a
  random goal's).
- **Alice plays past Bobs:** each slot, with probability ``past_bob_share``, scores Alice's reward (§6.3)
  against a snapshot of Bob's actor (with Bob's exploration noise) trying her goal from the same s0,
  instead of against the current Bob; the current Bob still plays and learns the slot. The extra
  episodes count as the teacher's env steps.

Until the first snapshot every slot is played as in ASP. One Alice only (``num_alices`` 1, ``turns``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp
from flax import struct

from asp_jax.agents import td3
from asp_jax.config import ConfigError, option
from asp_jax.curricula import asp as asp_mod
from asp_jax.curricula.asp import ASP, ASPConfig, ASPState
from asp_jax.rollout import bob_episode


@dataclass(frozen=True)
class PastConfig(ASPConfig):
    """``curriculum.asp_past``: ASP's options and the pool's."""

    pool_size: int = option(4, lo=1, doc="snapshots of Alice and of Bob's actor kept")
    snapshot_every: int = option(10, lo=1, doc="iterations between snapshots (the oldest is replaced)")
    past_alice_share: float = option(0.2, lo=0.0, hi=1.0, doc="share of slots a past Alice proposes for")
    past_bob_share: float = option(0.2, lo=0.0, hi=1.0, doc="share of slots where Alice is scored against a "
                                                            "past Bob")


@struct.dataclass
class PastState(ASPState):
    alice_pool: Any = None  # ppo.PPOState with a leading [pool_size] axis
    bob_pool: Any = None  # Bob's actor parameters with a leading [pool_size] axis
    snapshots: jax.Array = None  # int32, snapshots taken so far


def check(cfg, source: str) -> None:
    asp_mod.check(cfg, source)
    o = cfg.curriculum.options
    if o.num_alices != 1:
        raise ConfigError(f"{source}: curriculum.asp_past.num_alices = {o.num_alices}: the pool holds one "
                          "Alice's past versions; use 1")


class ASPPast(ASP):
    name = "asp_past"
    options = PastConfig
    check = staticmethod(check)
    moved = {}  # no configs of before issue 38
    columns = ASP.columns + ("past_bob_slots",)  # (a past Alice's slots: from_alice false in the curriculum files)

    def init(self, key: jax.Array) -> PastState:
        k_asp, k_bob = jax.random.split(key)
        base = super().init(k_asp)
        K = self.opts.pool_size
        actor = self.bob_spec.actor.init(k_bob, jnp.zeros((1, self.bob_spec.obs_dim)))  # shapes only until filled
        fields = {f.name: getattr(base, f.name) for f in dataclasses.fields(base)}
        return PastState(**fields, alice_pool=jax.tree.map(lambda x: jnp.repeat(x, K, 0), base.alices),
                         bob_pool=jax.tree.map(lambda x: jnp.repeat(x[None], K, 0), actor),
                         snapshots=jnp.zeros((), jnp.int32))

    def _draw(self, state, share: float, key: jax.Array) -> tuple[jax.Array, jax.Array]:
        """([B] slots that use the pool, [B] their pool indices), none before the first snapshot."""
        k_use, k_idx = jax.random.split(key)
        filled = jnp.minimum(state.snapshots, self.opts.pool_size)
        use = (jax.random.uniform(k_use, (self.num_envs,)) < share) & (filled > 0)
        idx = jax.random.randint(k_idx, (self.num_envs,), 0, jnp.maximum(filled, 1))
        return use, idx

    def slot_alices(self, state, alice, key):
        past, idx = self._draw(state, self.opts.past_alice_share, key)
        pick = lambda pool, now: jnp.where(past.reshape((-1,) + (1,) * now.ndim), pool[idx], now)
        return jax.tree.map(pick, state.alice_pool, alice), past

    def opponent(self, state, bob, inits, reset_keys, goals, key):
        k_draw, k_play = jax.random.split(key)
        past, idx = self._draw(state, self.opts.past_bob_share, k_draw)
        env, T = self.env, self.cfg.td3.max_steps

        def one(params, k_reset, q, g, k):  # a past Bob from the slot's s0, as the program starts Bob's
            act = lambda o, kk: td3.act(self.bob_spec, bob.replace(actor_params=params), o, kk)
            return bob_episode(env, act, env.reset(k_reset, init=q, goal=g), g, T, k)[1]

        res = jax.vmap(one)(jax.tree.map(lambda x: x[idx], state.bob_pool), reset_keys, inits, goals,
                            jax.random.split(k_play, self.num_envs))
        return past, res, bob.actor_params

    def opponent_outcome(self, opponent, bob):
        past, res, _ = opponent
        return jnp.where(past, res.length, bob.length), jnp.where(past, res.success, bob.success)

    def learn(self, state, record, from_alice, bob, buffer, key):
        new, buffer, metrics = super().learn(state, record, from_alice, bob, buffer, key)
        past_bob, res, actor = record[5]
        due = new.iteration % self.opts.snapshot_every == 0
        slot = state.snapshots % self.opts.pool_size
        put = lambda pool, x: jnp.where(due, pool.at[slot].set(x), pool)
        alice_pool = jax.tree.map(put, state.alice_pool, jax.tree.map(lambda x: x[0], new.alices))
        bob_pool = jax.tree.map(put, state.bob_pool, actor)
        extra_steps = jnp.sum(jnp.where(past_bob, res.length, 0))
        new = new.replace(alice_pool=alice_pool, bob_pool=bob_pool, snapshots=state.snapshots + due,
                          env_steps=new.env_steps + extra_steps)
        return new, buffer, metrics | {"past_bob_slots": jnp.mean(past_bob.astype(jnp.float32))}

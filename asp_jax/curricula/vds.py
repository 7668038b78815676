"""Value-disagreement sampling (VDS; Zhang, Abbeel & Pinto 2020), a goal teacher of the literature to set
against ASP (issue 20): Bob's goals are drawn where his critics disagree about the value.

Each slot draws ``curriculum.vds.candidates`` goals from the target goal space and scores each by the
disagreement of Bob's critic ensemble (TD3's twin critics) at his initial state and his own action,
``std_i Q_i(s0 || g, mu(s0 || g))``; the slot's goal is drawn with probability proportional to the
score (uniformly when every score is 0). The teacher has no learner: Bob's critics, trained anyway,
carry the signal, so the goals move to the frontier of what Bob can reach as the critics learn.

Its goals count as the teacher's (``from_alice``), so ``alice_goal_success`` is Bob's success on them.
Bob's minibatches are as under random goals (``curricula.base``; relabelled with ``curriculum.hindsight``).
"""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp

from asp_jax.agents import td3
from asp_jax.config import ConfigError, option
from asp_jax.curricula.base import Teacher


@dataclass(frozen=True)
class VDSConfig:
    """``curriculum.vds``."""

    candidates: int = option(64, lo=1, doc="target-space goals scored per slot by Bob's critic disagreement")


def disagreement(spec, bob, obs: jax.Array, goals: jax.Array) -> jax.Array:
    """std over Bob's critics of Q_i(obs || g, mu(obs || g)) for each of the goals [N, goal_dim]: [N]."""
    x = jnp.concatenate([jnp.broadcast_to(obs, goals.shape[:-1] + obs.shape[-1:]), goals], -1)
    q = td3.q_values(spec, bob, x, td3.act(spec, bob, x))  # [num_critics, N]
    return jnp.std(q, axis=0)


def choose(key: jax.Array, score: jax.Array) -> jax.Array:
    """An index drawn with probability proportional to ``score`` [N] (uniform when all are 0)."""
    total = jnp.sum(score)
    p = jnp.where(total > 0, score / jnp.where(total > 0, total, 1.0), 1.0 / score.shape[0])
    return jax.random.choice(key, score.shape[0], p=p)


class VDS(Teacher):
    name = "vds"
    options = VDSConfig
    moved = {"vds_candidates": "candidates"}

    @staticmethod
    def check(cfg, source: str) -> None:
        Teacher.check(cfg, source)
        if cfg.td3.algo != "td3":
            raise ConfigError(f"{source}: curriculum.name = 'vds' scores goals by the disagreement of TD3's twin "
                              f"critics; td3.algo = {cfg.td3.algo!r} has one critic")

    def propose(self, state, bob, buffer, inits, random_goals, reset_keys, key):
        env, B, n = self.env, self.num_envs, self.opts.candidates
        s0 = jax.vmap(lambda k, q, g: env.reset(k, init=q, goal=g))(reset_keys, inits, random_goals)

        def one(obs, k):
            k_cand, k_pick = jax.random.split(k)
            cand = jax.vmap(env.sample_goal)(jax.random.split(k_cand, n))
            return cand[choose(k_pick, disagreement(self.bob_spec, bob, obs, cand))]

        goals = jax.vmap(one)(s0.obs, jax.random.split(key, B))
        return goals, jnp.ones((B,), bool), None

"""Random goals (thesis §7.3.1, the baseline of Figs 7.1 and 7.5): Bob's goals are drawn uniformly from the
target goal space, and the teacher learns nothing.

A teacher (``asp_jax.curricula``) is four pure functions of the program ``prog`` (its config, env and
specs) and one seed's ``SeedState``; this module is the simplest one, and the model for a new one:

- ``init(prog, key)``: the teacher's learner state (``SeedState.alice``); None here.
- ``propose(prog, st, inits, random_goals, reset_keys, key) -> (goals [B, goal_dim], from_alice [B],
  record)``: the iteration's goals, whether the teacher proposed each (else a target-space goal), and
  what ``learn`` needs of the proposal.
- ``learn(prog, st, record, from_alice, bob_result, buffer, key) -> (st, buffer, metrics)``: the teacher's
  update from Bob's outcome (and any transitions it adds to Bob's replay).
- ``minibatch(prog, buffer, idx, key) -> rows``: rows ``idx`` of Bob's replay as the minibatch of one
  update (the program draws ``idx``, uniformly or by priority); with ``curriculum.hindsight`` relabelled
  by HER.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from asp_jax import replay
from asp_jax.curricula import her


def init(prog, key: jax.Array) -> None:
    return None


def propose(prog, st, inits, random_goals, reset_keys, key):
    return random_goals, jnp.zeros((prog.num_envs,), bool), None


def learn(prog, st, record, from_alice, bob_result, buffer, key):
    return st, buffer, {}


def minibatch(prog, buffer, idx: jax.Array, key: jax.Array) -> dict:
    if prog.cfg.curriculum.hindsight:
        return her.minibatch(prog, buffer, idx, key)
    return replay.gather(buffer, idx)

"""Brax's own trainers (``brax.training.agents.ppo`` / ``sac``) on this package's pinned jax (issue 43).

brax 0.14.2's PPO, SAC and APG trainers (and ``brax.training.pmap.bcast_local_devices``) replicate their
training state with ``jax.device_put_replicated``, which jax 0.10.2 removed: the call stops at once with
``AttributeError: jax.device_put_replicated is deprecated; use jax.device_put instead``
(brax/training/agents/ppo/train.py:756, sac/train.py:111). :func:`jax_shims` puts back, only inside its
``with`` block, a public-API equivalent of jax 0.8's function (:func:`device_put_replicated`) and restores
the ``jax`` module as it found it on exit; nothing is patched at import. Nothing else of brax's PPO or SAC
needs a shim (``device_put_sharded``, removed with it, is not called by brax 0.14.2 or playground 0.2.0).

:func:`train_ppo` / :func:`train_sac` run Brax's trainer inside the shims on a Playground env (e.g.
``asp_jax.apps.playground.PlaygroundAdapter``) with Playground's ``wrap_for_brax_training``, by default
with ``full_reset=True``: its cached auto-reset would restart every env slot from its first state, so a
goal-conditioned task would train on ``num_envs`` fixed goals. brax and mujoco_playground are imported
only when those are called.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Iterator, Sequence
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec

# brax's pmap axis name: a state put here then has the type (mesh axis) of the states brax's pmaps return,
# so its epoch and evaluation programs compile once, not again at the second call (jax's own function named
# the axis "_device_put_replicated": PPO's epoch compiled twice, its evaluation three times)
_AXIS = "i"


def device_put_replicated(x: Any, devices: Sequence[jax.Device]) -> Any:
    """jax 0.8's ``jax.device_put_replicated``: each leaf of ``x`` stacked ``len(devices)`` times along a
    new leading axis, slice ``i`` on ``devices[i]`` (what ``jax.pmap`` takes as a replicated argument)."""
    if not isinstance(devices, Sequence) or not devices:
        raise ValueError("`devices` argument to `device_put_replicated must be a non-empty sequence.")
    sharding = NamedSharding(Mesh(np.array(devices), (_AXIS,)), PartitionSpec(_AXIS))
    return jax.tree.map(lambda a: jax.device_put(jnp.stack([jnp.asarray(a)] * len(devices)), sharding), x)


SHIMS = {"device_put_replicated": device_put_replicated}


@contextlib.contextmanager
def jax_shims() -> Iterator[None]:
    """Supplies :data:`SHIMS` as attributes of ``jax`` inside the block, where this jax lacks them;
    removes exactly those on exit (nested blocks and a jax that still has them are left alone)."""
    added = [name for name in SHIMS if name not in vars(jax)]
    for name in added:
        setattr(jax, name, SHIMS[name])
    try:
        yield
    finally:
        for name in added:
            delattr(jax, name)


def _train(module: str, env, full_reset: bool, kwargs: dict):
    import importlib

    from mujoco_playground import wrapper

    train = importlib.import_module(f"brax.training.agents.{module}.train").train
    wrap = functools.partial(wrapper.wrap_for_brax_training, full_reset=full_reset)
    with jax_shims():
        return train(environment=env, wrap_env_fn=wrap, **kwargs)


def train_ppo(env, full_reset: bool = True, **kwargs):
    """``brax.training.agents.ppo.train.train(environment=env, ...)`` under :func:`jax_shims` with
    Playground's training wrapper. Returns Brax's ``(make_policy, params, metrics)``."""
    return _train("ppo", env, full_reset, kwargs)


def train_sac(env, full_reset: bool = True, **kwargs):
    """``brax.training.agents.sac.train.train(environment=env, ...)``, as :func:`train_ppo`."""
    return _train("sac", env, full_reset, kwargs)

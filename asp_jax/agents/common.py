"""Shared learner plumbing: Adam with traced learning rate and gradient clipping, Polyak averaging.

The optimiser state is optax's ``scale_by_adam`` state (shape-only, no hyperparameters in it); the
learning rate and the clip norm are traced arrays read from the learner's ``hyper`` at every step, so
a ``vmap`` over learners with different learning rates is one program. This plays the role of
``optax.inject_hyperparams`` with a single source of truth (``state.hyper``).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax
import jax.numpy as jnp
import optax


def adam(eps: float) -> optax.GradientTransformation:
    return optax.scale_by_adam(eps=eps)


def clip_by_global_norm(grads: Any, max_norm: jax.Array) -> tuple[Any, jax.Array]:
    """Scales ``grads`` to global norm <= ``max_norm``; ``max_norm <= 0`` means no clipping."""
    norm = optax.tree.norm(grads)
    scale = jnp.where((max_norm > 0) & (norm > max_norm), max_norm / (norm + 1e-12), 1.0)
    return jax.tree_util.tree_map(lambda g: g * scale, grads), norm


def apply_adam(
    tx: optax.GradientTransformation, params: Any, grads: Any, opt_state: Any, lr: jax.Array,
    max_grad_norm: jax.Array,
) -> tuple[Any, Any, jax.Array]:
    grads, norm = clip_by_global_norm(grads, max_grad_norm)
    updates, opt_state = tx.update(grads, opt_state, params)
    params = jax.tree_util.tree_map(lambda p, u: p - lr * u, params, updates)
    return params, opt_state, norm


def polyak(target: Any, online: Any, tau: jax.Array) -> Any:
    return jax.tree_util.tree_map(lambda t, o: (1.0 - tau) * t + tau * o, target, online)


def as_hyper(cls, defaults, hyper) -> Any:
    """``hyper`` (or the defaults) as a ``cls`` of float32 arrays; partial dicts override defaults."""
    if hyper is None:
        hyper = defaults
    elif isinstance(hyper, dict):
        hyper = defaults.replace(**hyper)
    return jax.tree_util.tree_map(lambda x: jnp.asarray(x, jnp.float32), hyper)


def from_section(cls, section: Any, **fixed: Any) -> Any:
    """``cls(**fixed)`` with each of its other fields that the config ``section`` holds read from it, so a
    learner's Spec and Hyper take their values (and defaults) from the config alone."""
    names = [f.name for f in dataclasses.fields(cls) if f.name not in fixed and hasattr(section, f.name)]
    return cls(**{n: getattr(section, n) for n in names}, **fixed)

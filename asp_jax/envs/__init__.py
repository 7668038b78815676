"""Environment registry: ``make(name, **overrides)``.

Envs register a factory with :func:`register`. ``make_from_config(cfg.env)`` passes only the options
an env understands (each factory declares them), so a config can carry fields for other envs.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

from asp_jax import config
from asp_jax.envs.base import GoalEnv, State
from asp_jax.envs.maze import PointMaze
from asp_jax.envs.pointmass import PointMass
from asp_jax.envs.ur3e import UR3e

_REGISTRY: dict[str, Callable[..., Any]] = {"pointmass": PointMass, "maze": PointMaze, "ur3e": UR3e}


def register(name: str, factory: Callable[..., Any]) -> None:
    """Adds an env factory under ``name``; a config may then name it (``env.name``)."""
    _REGISTRY[name] = factory
    if name not in config.ENV_NAMES:
        config.ENV_NAMES.append(name)


def names() -> list[str]:
    return sorted(_REGISTRY)


def eval_columns() -> tuple[str, ...]:
    """The evaluation columns registered envs declare (``eval_columns``, the names their ``eval_metrics``
    return), for readers of metrics.csv."""
    return tuple(dict.fromkeys(c for f in _REGISTRY.values() for c in getattr(f, "eval_columns", ())))


def make(name: str, **overrides: Any):
    """Builds a registered env; unknown names and options raise ``ValueError`` naming what is allowed."""
    if name not in _REGISTRY:
        raise ValueError(f"unknown env {name!r}; registered: {', '.join(sorted(_REGISTRY))}")
    factory = _REGISTRY[name]
    params = inspect.signature(factory).parameters
    unknown = sorted(set(overrides) - set(params))
    if unknown:
        raise ValueError(f"env {name!r} has no option {unknown[0]!r}; options: {', '.join(params)}")
    return factory(**overrides)


def make_from_config(env_cfg) -> Any:
    """Builds ``env_cfg.name`` with the fields of ``EnvConfig`` its factory accepts."""
    if env_cfg.name not in _REGISTRY:
        raise ValueError(f"unknown env {env_cfg.name!r}; registered: {', '.join(sorted(_REGISTRY))}")
    params = inspect.signature(_REGISTRY[env_cfg.name]).parameters
    kwargs = {k: getattr(env_cfg, k) for k in params if hasattr(env_cfg, k)}
    return _REGISTRY[env_cfg.name](**kwargs)


__all__ = ["GoalEnv", "State", "eval_columns", "make", "make_from_config", "names", "register"]

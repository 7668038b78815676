"""A JAX ring buffer of transitions: fixed capacity, static shapes, one per seed (SPEC §2).

API (all pure; ``vmap`` over seeds for one buffer per seed):
- ``init(capacity, example) -> ReplayState``: ``example`` is one transition, any pytree of arrays (or
  ``jax.ShapeDtypeStruct``) without a leading axis, e.g. ``td3.Transition`` or a dict with extra fields
  (achieved goals, episode ids for HER). Checks first that the buffer fits in RAM (``check_memory``).
- ``add(state, batch, mask) -> ReplayState``: ``batch`` leaves ``[N, ...]``, ``mask [N]`` bool. The
  valid rows are compacted (their order kept) and written at ``pos, pos+1, ...`` mod capacity.
- ``add_trajectories(state, traj, mask)``: leaves ``[N, T, ...]``, ``mask [N, T]``. Trajectory i's valid
  steps are written contiguously and in order, trajectory after trajectory, so the steps after
  position p of the same episode sit at p+1, p+2, ... (mod capacity): what HER's ``future`` needs.
- ``sample_indices(state, key, n) -> [n] int32`` uniform over the valid rows; ``gather(state, idx)``;
  ``sample(state, key, n)`` = both.
- ``memory_bytes(capacity, example, seeds=1)``; ``check_memory(...)`` raises ``BufferTooLarge`` (a
  ``MemoryError`` and a ``UserError``: the CLI prints it as one line) naming the bytes needed and available.

Prioritized replay (Schaul et al. 2016, proportional; the thesis's proposal of §7.4 and §8, with its bias
towards the most recent experiences), when ``init(..., prioritized=True)``, which returns a
``PrioritizedReplayState``: its ``priority`` is a ``flashbax`` sum tree of leaf values ``p_i^alpha``, new
rows get the largest leaf value written so far (as Dopamine), and
- ``sample_prioritized(state, key, n, beta, recent, window) -> (idx [n], weight [n])``: of the ``n`` rows a
  share ``1 - recent`` is drawn by priority (stratified, as Schaul et al.) and a share ``recent`` uniformly
  from the ``window`` newest rows, so row i has probability
  ``P(i) = (1 - recent) p_i^alpha / sum_j p_j^alpha + recent [i among the newest] / min(window, size)``;
  ``weight = (size P(i))^-beta``, divided by the minibatch's largest (as Dopamine);
- ``set_priorities(state, idx, td_abs, alpha, eps)``: leaves ``(|td| + eps)^alpha`` (a repeated row: its last).
Cost of the sum tree, measured: 0.17 ms per update (0.11 ms of it drawing) for 1,000 draws and writes of 32
rows on 2^20 leaves (AMD EPYC, 2 cores shared with two training runs).

``pos`` is the next write position and ``size`` the number of valid rows (<= capacity). Rows are
filled from 0 and never freed, so the valid rows are always ``[0, size)``. Sampling an empty buffer
returns row 0 (zeros); callers start updating after ``learning_starts`` transitions.
If one ``add`` holds more valid rows than the capacity, only the last ``capacity`` are kept.
"""

from __future__ import annotations

import os
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from flashbax.buffers import sum_tree
from flax import struct

from asp_jax.errors import UserError


@struct.dataclass
class ReplayState:
    data: Any  # pytree, leaves [capacity, ...]
    pos: jax.Array  # int32 scalar: next write row
    size: jax.Array  # int32 scalar: valid rows

    @property
    def capacity(self) -> int:
        """Rows per buffer. Inside ``vmap`` only: on a stacked [seeds, ...] state this is the seed count."""
        return jax.tree_util.tree_leaves(self.data)[0].shape[0]


@struct.dataclass
class PrioritizedReplayState(ReplayState):
    """A replay with priorities (a subclass, so a uniform replay's state, and its checkpoints, are unchanged)."""

    priority: Any  # flashbax SumTreeState of p_i^alpha over the rows


def memory_bytes(capacity: int, example: Any, seeds: int = 1) -> int:
    """Bytes of the buffer's data: capacity x seeds x (bytes of one transition)."""
    per_row = sum(
        int(np.prod(np.shape(x))) * np.dtype(x.dtype).itemsize for x in jax.tree_util.tree_leaves(example)
    )
    return int(capacity) * int(seeds) * per_row


def available_memory_bytes() -> int:
    try:
        import psutil

        return int(psutil.virtual_memory().available)
    except ImportError:  # pragma: no cover - psutil is optional
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))


def _gib(n: int) -> str:
    return f"{n / 2**30:.2f} GiB"


class BufferTooLarge(UserError, MemoryError):
    """The configured buffers do not fit in RAM: a config error, found before anything is allocated."""


def check_memory(capacity: int, example: Any, seeds: int = 1, fraction: float = 0.9, extra: int = 0) -> int:
    """Raises ``BufferTooLarge`` if the buffers would take more than ``fraction`` of available RAM; ``extra``:
    bytes that come with them (a sum tree of priorities, a demonstration buffer), counted for all seeds."""
    rows = memory_bytes(capacity, example, seeds)
    need, avail = rows + int(extra), available_memory_bytes()
    if need > fraction * avail:
        per_row = rows // max(1, capacity * seeds)
        more = f" + {_gib(extra)} of sum tree and demonstration buffer" if extra else ""
        raise BufferTooLarge(
            f"replay buffer needs {_gib(need)} ({capacity} transitions x {seeds} seeds x {per_row} bytes{more}) "
            f"but only {_gib(avail)} of RAM is available; lower td3.buffer_size, curriculum.asp.demo_buffer_size "
            "or train.seeds"
        )
    return need


def init(capacity: int, example: Any, check: bool = True, prioritized: bool = False) -> ReplayState:
    capacity = int(capacity)
    if capacity < 1:
        raise ValueError(f"replay capacity must be >= 1, got {capacity}")
    if check:
        check_memory(capacity, example)
    data = jax.tree_util.tree_map(lambda x: jnp.zeros((capacity, *np.shape(x)), x.dtype), example)
    if prioritized:
        return PrioritizedReplayState(data=data, pos=jnp.int32(0), size=jnp.int32(0), priority=sum_tree.init(capacity))
    return ReplayState(data=data, pos=jnp.int32(0), size=jnp.int32(0))


def _check_batch(state: ReplayState, batch: Any, lead: tuple[int, ...]) -> None:
    s_leaves, s_def = jax.tree_util.tree_flatten(state.data)
    b_leaves, b_def = jax.tree_util.tree_flatten(batch)
    if s_def != b_def:
        raise ValueError(f"batch structure {b_def} does not match the buffer's {s_def}")
    for s, b in zip(s_leaves, b_leaves, strict=True):
        if tuple(b.shape) != lead + tuple(s.shape[1:]):
            raise ValueError(f"batch leaf has shape {b.shape}, expected {lead + tuple(s.shape[1:])}")


def add(state: ReplayState, batch: Any, mask: jax.Array) -> ReplayState:
    mask = jnp.asarray(mask, bool)
    if mask.ndim != 1:
        raise ValueError(f"mask must be [N], got shape {mask.shape}")
    n_rows = mask.shape[0]
    _check_batch(state, batch, (n_rows,))
    cap = state.capacity
    n = jnp.sum(mask, dtype=jnp.int32)
    rank = jnp.cumsum(mask, dtype=jnp.int32) - 1  # position among the valid rows
    # Keep only the last `cap` valid rows so no two writes land on the same row.
    keep = mask & (rank >= n - cap)
    dest = jnp.where(keep, (state.pos + rank) % cap, cap)  # cap = out of bounds: dropped
    data = jax.tree_util.tree_map(
        lambda buf, x: buf.at[dest].set(x.astype(buf.dtype), mode="drop"), state.data, batch
    )
    state = state.replace(data=data, pos=(state.pos + n) % cap, size=jnp.minimum(state.size + n, cap))
    if isinstance(state, PrioritizedReplayState):  # new rows get the largest priority so far
        tree = state.priority
        leaf = jnp.where(keep, dest, 2**tree.tree_depth)  # dropped rows: past every leaf, ignored
        state = state.replace(priority=sum_tree.set_batch_bincount(tree, leaf, jnp.full(leaf.shape,
                                                                                        tree.max_recorded_priority)))
    return state


def add_trajectories(state: ReplayState, traj: Any, mask: jax.Array) -> ReplayState:
    mask = jnp.asarray(mask, bool)
    if mask.ndim != 2:
        raise ValueError(f"mask must be [N, T], got shape {mask.shape}")
    n, t = mask.shape
    _check_batch(state, traj, (n, t))
    flat = jax.tree_util.tree_map(lambda x: x.reshape(n * t, *x.shape[2:]), traj)  # row-major: i, then t
    return add(state, flat, mask.reshape(n * t))


def sample_indices(state: ReplayState, key: jax.Array, n: int) -> jax.Array:
    return jax.random.randint(key, (n,), 0, jnp.maximum(state.size, 1), dtype=jnp.int32)


def gather(state: ReplayState, idx: jax.Array) -> Any:
    return jax.tree_util.tree_map(lambda x: x[idx], state.data)


def sample(state: ReplayState, key: jax.Array, n: int) -> Any:
    return gather(state, sample_indices(state, key, n))


def _recent_count(state: ReplayState, window: int) -> jax.Array:
    return jnp.maximum(jnp.minimum(window, state.size), 1)


def sample_prioritized(state: ReplayState, key: jax.Array, n: int, beta: float | jax.Array,
                       recent: float = 0.0, window: int = 1) -> tuple[jax.Array, jax.Array]:
    """``n`` rows by priority with a share ``recent`` from the ``window`` newest, and their importance weights."""
    tree = state.priority
    k_tree, k_pick, k_recent = jax.random.split(key, 3)
    size = jnp.maximum(state.size, 1)
    by_priority = jnp.minimum(sum_tree.stratified_sample(tree, n, k_tree), size - 1)  # float round-off
    m = _recent_count(state, window)
    newest = (state.pos - 1 - jax.random.randint(k_recent, (n,), 0, m)) % state.capacity
    idx = jnp.where(jax.random.uniform(k_pick, (n,)) < recent, newest, by_priority).astype(jnp.int32)
    total = jnp.maximum(tree.nodes[0], jnp.finfo(jnp.float32).tiny)
    is_new = (state.pos - 1 - idx) % state.capacity < m
    prob = (1.0 - recent) * sum_tree.get_batch(tree, idx) / total + recent * is_new / m
    w = (size * jnp.maximum(prob, jnp.finfo(jnp.float32).tiny)) ** (-beta)
    return idx, w / jnp.max(w)


def set_priorities(state: ReplayState, idx: jax.Array, td_abs: jax.Array, alpha: float, eps: float) -> ReplayState:
    values = (jnp.abs(td_abs) + eps) ** alpha
    return state.replace(priority=sum_tree.set_batch_scan(state.priority, idx, values.astype(jnp.float32)))


__all__ = [
    "BufferTooLarge", "PrioritizedReplayState", "ReplayState", "add", "add_trajectories", "available_memory_bytes",
    "check_memory", "gather", "init", "memory_bytes", "sample", "sample_indices", "sample_prioritized",
    "set_priorities",
]

"""Spread a batched program over several XLA host (CPU) devices.

XLA's CPU backend runs one program per device; by default a process has one CPU device, and small
elementwise loops (MJX, the UR3e env) mostly run on one core. Exposing N host devices and sharding the
batch axis over them runs N copies of the per-device program in parallel, one per device thread.

The device count must be fixed before jax initialises its CPU backend, i.e. before the first
``import jax`` that creates a backend (``asp_jax._runtime`` sets its flags at ``import asp_jax``)::

    import os
    from asp_jax.sharding import host_device_flags
    os.environ["XLA_FLAGS"] = host_device_flags(2, os.environ.get("XLA_FLAGS", ""))
    import asp_jax, jax                     # jax.devices() -> 2 CPU devices

Then, for a function whose inputs and outputs all carry the batch on a known axis::

    fn, args = shard_batch(fn, batch_mesh(), args, in_axes=0, out_axes=0)
    out = fn(*args)

This module imports no jax at module level, so ``host_device_flags`` can be used before jax starts.
"""

from __future__ import annotations

import re

from asp_jax.errors import UserError

DEVICE_FLAG = "--xla_force_host_platform_device_count"


def host_device_flags(n: int, flags: str = "") -> str:
    """``flags`` (an ``XLA_FLAGS`` value) with the host device count set to ``n`` (replacing any)."""
    if n < 1:
        raise ValueError(f"host device count must be >= 1, got {n}")
    flags = re.sub(rf"{DEVICE_FLAG}=\S*", "", flags).strip()
    return f"{flags} {DEVICE_FLAG}={n}".strip()


def batch_mesh(n: int | None = None, axis: str = "batch"):
    """A 1-D mesh over the first ``n`` CPU devices (all if None)."""
    import jax
    import numpy as np
    from jax.sharding import Mesh

    devices = jax.devices("cpu")
    n = len(devices) if n is None else n
    if n > len(devices):
        raise ValueError(f"{n} devices asked for, jax has {len(devices)}; set XLA_FLAGS with "
                         f"host_device_flags({n}) before jax starts")
    return Mesh(np.array(devices[:n]), (axis,))


def _spec(ndim: int, axis: int, name: str):
    from jax.sharding import PartitionSpec as P

    axis = axis % ndim
    return P(*([None] * axis + [name]))


def _shardings(mesh, tree, axes):
    """NamedSharding per leaf: ``axes`` is one int for every leaf or a tuple, one int per top-level entry.
    Leaves of rank 0 or whose batch axis is absent are replicated."""
    import jax
    from jax.sharding import NamedSharding
    from jax.sharding import PartitionSpec as P

    name = mesh.axis_names[0]

    def one(x, axis):
        ndim = getattr(x, "ndim", 0)
        if ndim == 0 or axis is None or not -ndim <= axis < ndim or x.shape[axis] == 0:
            return NamedSharding(mesh, P())
        if x.shape[axis] % mesh.size:
            raise ValueError(f"batch axis {axis} of shape {x.shape} is not a multiple of {mesh.size} devices")
        return NamedSharding(mesh, _spec(ndim, axis, name))

    if isinstance(axes, int) or axes is None:
        return jax.tree.map(lambda x: one(x, axes), tree)
    if len(axes) != len(tree):
        raise ValueError(f"{len(axes)} axes for {len(tree)} entries")
    return type(tree)(jax.tree.map(lambda x, a=a: one(x, a), t) for t, a in zip(tree, axes))


def shard_batch(fn, mesh, args: tuple, in_axes=0, out_axes=0, **jit_kwargs):
    """``jax.jit(fn)`` with the batch axis of every input and output split over ``mesh`` (data parallel:
    XLA partitions the program; batched envs need no communication), and ``args`` placed accordingly.

    ``in_axes``/``out_axes``: the batch axis, one int for all leaves or a tuple with one int per positional
    argument / output entry. Returns ``(jitted_fn, placed_args)``. A leaf with no batch axis (rank 0,
    or size 0 such as MJX's empty constraint arrays) is replicated."""
    import jax

    in_sh = _shardings(mesh, tuple(args), in_axes)
    placed = tuple(jax.device_put(a, s) for a, s in zip(args, in_sh))
    out_shape = jax.eval_shape(fn, *args)
    out_sh = _shardings(mesh, out_shape, out_axes)
    return jax.jit(fn, in_shardings=in_sh, out_shardings=out_sh, **jit_kwargs), placed


class MeshError(UserError, ValueError):
    """The seeds (and episodes) cannot be laid out on the devices asked for: one line for the user."""


def set_host_devices(n: int) -> None:
    """Asks XLA for ``n`` CPU devices in this process (``XLA_FLAGS``). Only works before jax creates its
    CPU backend; raises ``RuntimeError`` if that already happened with another count."""
    import os

    from asp_jax import _runtime

    if _runtime._backend_initialised():
        import jax

        have = len(jax.devices("cpu"))
        if have != n:
            raise RuntimeError(f"jax already started with {have} CPU device(s); {n} must be asked for before "
                               "the first computation (asp-jax train --devices N, or XLA_FLAGS)")
        return
    os.environ["XLA_FLAGS"] = host_device_flags(n, os.environ.get("XLA_FLAGS", ""))


def seed_devices(seeds: int, devices: int) -> int:
    """How many devices the seed axis is split over: the largest divisor of ``seeds`` not above
    ``devices`` (every device then holds the same number of whole seeds)."""
    return max(k for k in range(1, max(1, min(seeds, devices)) + 1) if seeds % k == 0)


def train_mesh(seeds: int, num_envs: int, devices: int | None = None, seed_axis: str = "seeds",
               batch_axis: str = "batch", split_episodes: bool = False):
    """The trainer's 2-D mesh ``(seeds, batch)``: the seed axis over ``seed_devices(seeds, devices)``
    devices and, with ``split_episodes`` and devices left over (fewer seeds than devices), each seed's B
    parallel episodes over the largest divisor of ``num_envs`` that fits in the rest (the batch axis has
    size 1 otherwise). ``devices=None``: all of jax's devices (every process's, in a multi-process run,
    where the mesh must use all of them)."""
    import jax
    import numpy as np
    from jax.sharding import Mesh

    avail = jax.devices()
    want = len(avail) if devices is None else devices
    if want > len(avail):
        raise MeshError(f"{want} devices asked for, jax sees {len(avail)} ({avail[0].platform})")
    n_s = seed_devices(seeds, want)
    n_b = seed_devices(num_envs, want // n_s) if split_episodes else 1
    if jax.process_count() > 1 and n_s * n_b != len(avail):
        raise MeshError(f"{seeds} seeds x {num_envs} parallel episodes cannot be split over all {len(avail)} "
                         f"devices of the {jax.process_count()} processes; use a multiple of {len(avail)} seeds")
    return Mesh(np.array(avail[:n_s * n_b]).reshape(n_s, n_b), (seed_axis, batch_axis))


def leading_axis_sharding(mesh, tree):
    """NamedSharding splitting axis 0 of every leaf of ``tree`` over ``mesh`` (the vmapped seed axis)."""
    import jax
    from jax.sharding import NamedSharding
    from jax.sharding import PartitionSpec as P

    spec = NamedSharding(mesh, P(mesh.axis_names[0]))
    return jax.tree.map(lambda _: spec, tree)


__all__ = ["DEVICE_FLAG", "MeshError", "batch_mesh", "host_device_flags", "leading_axis_sharding", "seed_devices",
           "set_host_devices", "shard_batch", "train_mesh"]

"""Spread a batched program over several XLA host (CPU) devices.

XLA's CPU backend runs one program per device; by default a process has one CPU device, and small
elementwise loops (MJX, the UR3e env) mostly run on one core. Exposing N host devices and sharding the
batch axis over them runs N copies of the per-device program in parallel, one per device thread.

The device count must be fixed before jax initialises its CPU backend, i.e. before the first computation
or device query (importing jax creates no backend; ``asp_jax._runtime`` sets its flags at ``import asp_jax``)::

    import os
    from asp_jax.sharding import host_device_flags
    os.environ["XLA_FLAGS"] = host_device_flags(2, os.environ.get("XLA_FLAGS", ""))
    import asp_jax, jax                     # jax.devices() -> 2 CPU devices

The trainer's mesh (``train_mesh``) splits the vmapped seed axis (and optionally each seed's B
episodes) over the devices; ``leading_axis_sharding`` lays a pytree's seed axis on it.
"""

from __future__ import annotations

import os
import re

import jax
import numpy as np
from jax.sharding import Mesh, NamedSharding
from jax.sharding import PartitionSpec as P

from asp_jax import _runtime
from asp_jax.errors import UserError

DEVICE_FLAG = "--xla_force_host_platform_device_count"


def host_device_flags(n: int, flags: str = "") -> str:
    """``flags`` (an ``XLA_FLAGS`` value) with the host device count set to ``n`` (replacing any)."""
    if n < 1:
        raise ValueError(f"host device count must be >= 1, got {n}")
    flags = re.sub(rf"{DEVICE_FLAG}=\S*", "", flags).strip()
    return f"{flags} {DEVICE_FLAG}={n}".strip()


class MeshError(UserError, ValueError):
    """The seeds (and episodes) cannot be laid out on the devices asked for: one line for the user."""


def set_host_devices(n: int) -> None:
    """Asks XLA for ``n`` CPU devices in this process (``XLA_FLAGS``). Only works before jax creates its
    CPU backend; raises ``RuntimeError`` if that already happened with another count."""
    if _runtime._backend_initialised():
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


def seed_axis_sharding(mesh) -> NamedSharding:
    """The sharding of an array split on its leading (seed) axis over ``mesh``'s first axis; as a jit
    ``in_shardings`` / ``out_shardings`` it applies to every leaf."""
    return NamedSharding(mesh, P(mesh.axis_names[0]))


def leading_axis_sharding(mesh, tree):
    """NamedSharding splitting axis 0 of every leaf of ``tree`` over ``mesh`` (the vmapped seed axis)."""
    spec = seed_axis_sharding(mesh)
    return jax.tree.map(lambda _: spec, tree)


__all__ = ["DEVICE_FLAG", "MeshError", "host_device_flags", "leading_axis_sharding", "seed_axis_sharding",
           "seed_devices", "set_host_devices", "train_mesh"]

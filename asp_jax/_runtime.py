"""Process-wide JAX/XLA settings that must be in place before jax initialises its CPU backend.

Imported first by ``asp_jax/__init__.py``.

- XLA's CPU fusion emitters (on by default since jax 0.7.2) make MJX under ``vmap`` ~100x slower on
  CPU (SPEC §7; measured in ``bench/bench_env.py``). We turn them off through ``XLA_FLAGS`` unless the
  user already chose a value for that flag. ``ASP_JAX_FUSION_EMITTERS=1`` keeps XLA's default.
- A persistent compilation cache (``JAX_COMPILATION_CACHE_DIR``, default ``~/.cache/asp_jax/jax``)
  so a second run of the same program skips compilation; set it to an empty string to disable.
- MJX prints two lines at import when NVIDIA Warp is absent (it is optional); we import it quietly.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys

FUSION_FLAG = "--xla_cpu_use_fusion_emitters"


def configure_xla_flags() -> None:
    flags = os.environ.get("XLA_FLAGS", "")
    if FUSION_FLAG in flags or os.environ.get("ASP_JAX_FUSION_EMITTERS", "0") == "1":
        return
    if "jax" in sys.modules and _backend_initialised():
        return  # too late to change flags for this process; the benchmark reports which mode is active
    os.environ["XLA_FLAGS"] = (flags + f" {FUSION_FLAG}=false").strip()


def _backend_initialised() -> bool:
    try:
        from jax._src import xla_bridge

        return bool(getattr(xla_bridge, "_backends", {}))
    except Exception:  # pragma: no cover - private API moved
        return False


def configure_cache() -> None:
    cache = os.environ.get("JAX_COMPILATION_CACHE_DIR")
    if cache is None:
        cache = os.path.join(os.path.expanduser("~"), ".cache", "asp_jax", "jax")
    if not cache:
        return
    import jax

    jax.config.update("jax_compilation_cache_dir", cache)
    # Cache every program that took noticeable time to compile, not only >1 s ones.
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.5)


def quiet_import_mjx() -> None:
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        try:
            import mujoco.mjx  # noqa: F401
        except ImportError:
            pass
    leftover = "\n".join(
        line for line in buf.getvalue().splitlines() if "warp" not in line.lower()
    )
    if leftover:
        print(leftover)


def fusion_emitters_disabled() -> bool:
    return f"{FUSION_FLAG}=false" in os.environ.get("XLA_FLAGS", "")


configure_xla_flags()

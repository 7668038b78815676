"""Process-wide JAX/XLA settings that must be in place before jax initialises its CPU backend.

Imported first by ``asp_jax/__init__.py``.

- XLA's CPU fusion emitters (on by default since jax 0.7.2) make MJX under ``vmap`` ~100x slower on
  CPU (SPEC §7; measured in ``bench/bench_env.py``). We turn them off through ``XLA_FLAGS`` unless the
  user already chose a value for that flag (``ASP_JAX_FUSION_EMITTERS=1`` keeps XLA's default) or
  jaxlib no longer knows the flag (0.11 and later); the trainer turns them back on per program where
  they help (``train.compiler_options``).
- A persistent compilation cache (``JAX_COMPILATION_CACHE_DIR``, default ``~/.cache/asp_jax/jax``)
  so a second run of the same program skips compilation; set it to an empty string to disable. Not at
  import: ``configure_cache`` runs when the trainer builds a program (``train.build_sharded``).
- MJX prints two lines at import when NVIDIA Warp is absent (it is optional); we import it quietly.
- jaxlib 0.10.x / 0.11.0 deadlock on CPU when several *batched* LAPACK QR calls run at once: each
  kernel (``lapack_*geqrf_ffi`` / ``*orgqr_ffi``) fans its batch out to XLA's intra-op thread pool
  (``jax::ParallelBatchMap``) and blocks until done, and when independent QR thunks occupy every
  pool thread nothing is left to run the fanned-out work (seen as a hang in
  ``jax.jit(jax.vmap(prog.init))`` with 2+ seeds and PPO's orthogonal init, hidden 128, on 2 cores).
  Inside ``with serial_cpu_qr():`` a batched QR on CPU lowers as a loop over the batch of unbatched
  LAPACK calls, which never touch the pool; the per-matrix LAPACK calls and so the results are
  unchanged (bitwise). Not at import: the trainer lowers its programs inside the block, and code that
  vmaps the learners' ``init`` itself wraps its ``jit`` call the same way. Later jaxlib releases compile
  the parallel path out; there the block does nothing.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys

FUSION_FLAG = "--xla_cpu_use_fusion_emitters"


def fusion_emitters_option_known() -> bool:
    """jaxlib 0.10 has the flag; jaxlib 0.11.2 aborts on it as an unknown ``XLA_FLAGS`` entry and refuses
    it as a compile option (seen in bench/GPU.md's test on jax 0.11.2), so from 0.11 on it is left out."""
    try:
        from importlib import metadata

        v = tuple(int(p) for p in metadata.version("jaxlib").split(".")[:2])
    except Exception:  # pragma: no cover - no or unparsable jaxlib: do not risk an abort
        return False
    return v < (0, 11)


def configure_xla_flags() -> None:
    flags = os.environ.get("XLA_FLAGS", "")
    if FUSION_FLAG in flags or os.environ.get("ASP_JAX_FUSION_EMITTERS", "0") == "1":
        return
    if not fusion_emitters_option_known():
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
    """Points jax's persistent compilation cache at ``JAX_COMPILATION_CACHE_DIR`` (default
    ``~/.cache/asp_jax/jax``; empty: off). Idempotent."""
    cache = os.environ.get("JAX_COMPILATION_CACHE_DIR")
    if cache is None:
        cache = os.path.join(os.path.expanduser("~"), ".cache", "asp_jax", "jax")
    if not cache:
        return
    import jax  # here, not at the top: this module runs before jax is imported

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


def _jaxlib_has_parallel_lapack_batches() -> bool:
    try:
        import jaxlib

        v = tuple(int(p) for p in jaxlib.__version__.split(".")[:3])
    except Exception:  # pragma: no cover - unparsable version: be safe, serialise
        return True
    return (0, 10, 0) <= v < (0, 11, 1)


@contextlib.contextmanager
def serial_cpu_qr():
    """While active, batched ``geqrf``/``householder_product`` (QR) lower on CPU as ``lax.map`` over the
    batch (see the module docstring); the previous lowering rules come back on exit, so nothing outside
    the block changes. The trainer lowers its programs inside it (``train.init_state``/``compile_chunk``).
    Yields whether the rules were patched (False where this jaxlib does not need it, or with
    ``ASP_JAX_SERIAL_LAPACK=0``)."""
    if os.environ.get("ASP_JAX_SERIAL_LAPACK", "1") == "0" or not _jaxlib_has_parallel_lapack_batches():
        yield False
        return
    try:
        import math

        from jax import lax
        from jax._src.interpreters import mlir
        from jax._src.lax import linalg
    except ImportError:  # pragma: no cover - private API moved
        yield False
        return
    cpu_rules = mlir._platform_specific_lowerings["cpu"]
    saved = {}
    for prim in (linalg.geqrf_p, linalg.householder_product_p):
        entry = cpu_rules.get(prim)
        if entry is None or getattr(entry.rule, "_asp_jax_serial", False):
            continue
        multiple = prim.multiple_results

        def rule(ctx, *args, _orig=entry.rule, _prim=prim, _multiple=multiple, **params):
            batch = ctx.avals_in[0].shape[:-2]
            if math.prod(batch) <= 1:
                return _orig(ctx, *args, **params)
            nb = len(batch)

            def serial(*xs):
                flat = [x.reshape((-1,) + x.shape[nb:]) for x in xs]
                out = lax.map(lambda ys: _prim.bind(*ys, **params), flat)
                outs = out if _multiple else [out]
                outs = [o.reshape(batch + o.shape[1:]) for o in outs]
                return outs if _multiple else outs[0]

            return mlir.lower_fun(serial, multiple_results=_multiple)(ctx, *args)

        rule._asp_jax_serial = True
        saved[prim] = entry
        mlir.register_lowering(prim, rule, platform="cpu", inline=entry.inline)
    try:
        yield bool(saved)
    finally:
        cpu_rules.update(saved)


def fusion_emitters_disabled() -> bool:
    return f"{FUSION_FLAG}=false" in os.environ.get("XLA_FLAGS", "")


def compile_time_first() -> bool:
    """``XLA_FLAGS`` asks for backend optimisation level 0: whoever set it wants short compiles (the tests)."""
    return "--xla_backend_optimization_level=0" in os.environ.get("XLA_FLAGS", "").split()


configure_xla_flags()

"""Process-wide XLA workarounds of ``asp_jax._runtime``."""

import os
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np

from asp_jax import _runtime


def test_fusion_emitters_are_off_for_mjx():
    assert _runtime.fusion_emitters_disabled()


def test_batched_qr_is_serialised_and_unchanged():
    """The patched lowering (a loop of unbatched LAPACK calls) gives bitwise the per-matrix results."""
    assert _runtime._jaxlib_has_parallel_lapack_batches() is False or _runtime.serialize_cpu_qr_batches() is False
    x = jax.random.normal(jax.random.PRNGKey(0), (6, 40, 24))
    text = jax.jit(jax.vmap(jnp.linalg.qr)).lower(x).as_text()
    batched_q, batched_r = jax.jit(jax.vmap(jnp.linalg.qr))(x)
    for i in range(x.shape[0]):
        q, r = jax.jit(jnp.linalg.qr)(x[i])
        np.testing.assert_array_equal(np.asarray(batched_q[i]), np.asarray(q))
        np.testing.assert_array_equal(np.asarray(batched_r[i]), np.asarray(r))
    if _runtime._jaxlib_has_parallel_lapack_batches():
        assert "while" in text  # lowered as a loop over the batch


def test_vmapped_orthogonal_init_with_several_seeds_does_not_hang():
    """jaxlib 0.10.x deadlocked here (several batched QR thunks holding every pool thread)."""
    code = (
        "import jax, jax.numpy as jnp\n"
        "from asp_jax.agents import ppo, td3\n"
        "from asp_jax import config as C\n"
        "cfg = C.from_dict({'ppo': {'hidden': 128}, 'td3': {'hidden': 128}})\n"
        "a = ppo.from_config(cfg.ppo, 32, 5); b = td3.from_config(cfg.td3, 19, 5)\n"
        "f = jax.jit(jax.vmap(lambda k: (ppo.init(a, k), td3.init(b, k))))\n"
        "for n in (2, 3, 4):\n"
        "    jax.block_until_ready(f(jax.random.split(jax.random.PRNGKey(n), n)))\n"
        "print('ok')\n"
    )
    env = dict(os.environ, JAX_COMPILATION_CACHE_DIR="")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=240)
    assert out.returncode == 0 and out.stdout.strip().endswith("ok"), out.stderr[-2000:]

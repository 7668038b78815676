"""Process-wide XLA workarounds of ``asp_jax._runtime``."""

import os
import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np

from asp_jax import _runtime, train
from asp_jax import config as C
from tests._tiny import HANG_GUARD_S

_COMPILED_AS = (
    "import asp_jax, jax, jax.numpy as jnp\n"
    "low = jax.jit(lambda x: jnp.tanh(jnp.sin(x) * 2 + x.sum(0)) @ x.T).lower(jnp.ones((64, 8)))\n"
    "default, off, on = (low.compile(compiler_options=o).as_text() for o in\n"
    "                    (None, {'xla_cpu_use_fusion_emitters': False}, {'xla_cpu_use_fusion_emitters': True}))\n"
    "assert off != on\n"
    "print('off' if default == off else 'on' if default == on else 'neither')\n"
)


def _default_compile(**env) -> str:
    """How XLA compiles by default in a fresh process that imports asp_jax first: as with the fusion
    emitters 'off' or 'on' (compared with the same program compiled with the option set explicitly)."""
    env = {k: v for k, v in os.environ.items() if k != "XLA_FLAGS"} | {"JAX_COMPILATION_CACHE_DIR": ""} | env
    out = subprocess.run([sys.executable, "-c", _COMPILED_AS], env=env, capture_output=True, text=True,
                         timeout=HANG_GUARD_S)
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout.strip().splitlines()[-1]


def test_fusion_emitters_are_off_for_mjx():
    """``import asp_jax`` makes XLA compile with its CPU fusion emitters off: checked on what XLA compiles,
    not on the flag string (which asp_jax itself writes). The control shows the check can fail: with
    ``ASP_JAX_FUSION_EMITTERS=1`` asp_jax leaves XLA's default, and the same program compiles as 'on'."""
    assert _default_compile() == "off"
    assert _default_compile(ASP_JAX_FUSION_EMITTERS="1") == "on"


def test_batched_qr_is_serialised_only_inside_the_block_and_unchanged():
    """Inside ``serial_cpu_qr`` a batched QR lowers as a loop of unbatched LAPACK calls with bitwise the
    per-matrix results; ``import asp_jax`` and leaving the block leave jax's own lowering in place."""
    x = jax.random.normal(jax.random.PRNGKey(0), (6, 40, 24))
    qr = lambda: jax.jit(lambda a: jax.vmap(jnp.linalg.qr)(a))  # a new function each time: jax caches
    outside = qr().lower(x).as_text()                              # lowerings per traced function
    with _runtime.serial_cpu_qr() as patched:
        inside = qr().lower(x).as_text()
        batched_q, batched_r = qr()(x)
    assert patched == _runtime._jaxlib_has_parallel_lapack_batches()
    assert qr().lower(x).as_text() == outside  # rules restored
    for i in range(x.shape[0]):
        q, r = jax.jit(jnp.linalg.qr)(x[i])
        np.testing.assert_array_equal(np.asarray(batched_q[i]), np.asarray(q))
        np.testing.assert_array_equal(np.asarray(batched_r[i]), np.asarray(r))
    if patched:
        assert "while" in inside and "while" not in outside  # lowered as a loop over the batch only inside


def test_vmapped_orthogonal_init_with_several_seeds_does_not_hang():
    """jaxlib 0.10.x deadlocked here (several batched QR thunks holding every pool thread); the learners'
    vmapped init is lowered inside ``serial_cpu_qr``, as the trainer's ``init_state`` does."""
    code = (
        "import jax, jax.numpy as jnp\n"
        "from asp_jax import _runtime\n"
        "from asp_jax.agents import ppo, td3\n"
        "from asp_jax import config as C\n"
        "cfg = C.from_dict({'ppo': {'hidden': 128}, 'td3': {'hidden': 128}})\n"
        "a = ppo.from_config(cfg.ppo, 32, 5); b = td3.from_config(cfg.td3, 19, 5)\n"
        "f = jax.jit(jax.vmap(lambda k: (ppo.init(a, k), td3.init(b, k))))\n"
        "with _runtime.serial_cpu_qr():\n"
        "    for n in (2, 3, 4):\n"
        "        jax.block_until_ready(f(jax.random.split(jax.random.PRNGKey(n), n)))\n"
        "print('ok')\n"
    )
    env = dict(os.environ, JAX_COMPILATION_CACHE_DIR="")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert out.returncode == 0 and out.stdout.strip().endswith("ok"), out.stderr[-2000:]


def test_auto_fusion_emitters_follow_the_physics_and_the_optimisation_level(monkeypatch):
    """``train.cpu_fusion_emitters: auto``: off for the UR3e (either physics), on otherwise, and off for every
    program where ``XLA_FLAGS`` asks for optimisation level 0 (as the tests do); an explicit choice always wins."""
    if not _runtime.fusion_emitters_option_known():
        assert train.compiler_options(C.from_dict({})) == {}
        return
    pm = C.from_dict({"env": {"name": "pointmass", "dim": 1}})
    mjx = C.from_dict({"env": {"name": "ur3e", "physics": "mjx"}})
    fast = C.from_dict({"env": {"name": "ur3e", "physics": "fast"}})
    on = C.from_dict({"env": {"name": "pointmass", "dim": 1}, "train": {"cpu_fusion_emitters": "enabled"}})
    emitters = lambda cfg: train.compiler_options(cfg)["xla_cpu_use_fusion_emitters"]
    monkeypatch.setenv("XLA_FLAGS", "--xla_cpu_use_fusion_emitters=false")
    assert (emitters(pm), emitters(mjx), emitters(fast), emitters(on)) == (True, False, False, True)
    monkeypatch.setenv("XLA_FLAGS", "--xla_cpu_use_fusion_emitters=false --xla_backend_optimization_level=0")
    assert (emitters(pm), emitters(mjx), emitters(on)) == (False, False, True)

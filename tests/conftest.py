import os

from tests._xla import TEST_XLA_FLAGS

# Tests share one persistent compilation cache inside the checkout (CI starts empty, reruns are faster).
os.environ.setdefault(
    "JAX_COMPILATION_CACHE_DIR", os.path.join(os.path.dirname(os.path.dirname(__file__)), ".jax_cache")
)
os.environ.setdefault("JAX_PLATFORMS", "cpu")
# Before jax starts (tests/_xla.py says why); a user's own XLA_FLAGS choice of the level is kept.
if "xla_backend_optimization_level" not in os.environ.get("XLA_FLAGS", ""):
    os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " " + TEST_XLA_FLAGS).strip()

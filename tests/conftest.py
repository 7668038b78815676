import os

# Tests share one persistent compilation cache inside the checkout (CI starts empty, reruns are faster).
os.environ.setdefault(
    "JAX_COMPILATION_CACHE_DIR", os.path.join(os.path.dirname(os.path.dirname(__file__)), ".jax_cache")
)
os.environ.setdefault("JAX_PLATFORMS", "cpu")

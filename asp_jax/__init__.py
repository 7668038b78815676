"""asp_jax: vectorised goal curricula (asymmetric self-play, random goals, HER) in JAX/MJX."""

from asp_jax import _runtime  # noqa: F401  (must run before jax initialises)

_runtime.configure_cache()
_runtime.quiet_import_mjx()

__version__ = "0.1.0"

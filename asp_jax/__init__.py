"""asp_jax: vectorised goal curricula (asymmetric self-play, random goals, HER) in JAX/MJX."""

# Before jax initialises: the CPU fusion-emitter flag and the batched-QR deadlock workaround
# (asp_jax._runtime). The compilation cache is set by the trainer when it builds a program.
from asp_jax import _runtime

_runtime.quiet_import_mjx()

__version__ = "0.1.0"

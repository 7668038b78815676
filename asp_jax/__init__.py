"""asp_jax: vectorised goal curricula (asymmetric self-play, random goals, HER) in JAX/MJX."""

# Before jax initialises: the CPU fusion-emitter flag (asp_jax._runtime), the one setting that cannot wait.
# The compilation cache and the batched-QR workaround are the trainer's, when it builds a program.
from asp_jax import _runtime

_runtime.quiet_import_mjx()

__version__ = "0.1.0"

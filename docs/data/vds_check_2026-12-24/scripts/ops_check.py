"""Elementwise float32 ops compiled with the CPU fusion emitters on and off: max |on - off| in ulps and the mean signed difference."""
import jax, jax.numpy as jnp, numpy as np
x = jnp.linspace(-12.0, 12.0, 2_000_001, dtype=jnp.float32)
p = jnp.linspace(1e-6, 30.0, 2_000_001, dtype=jnp.float32)
u = jnp.linspace(-0.999999, 0.999999, 2_000_001, dtype=jnp.float32)
ops = {"tanh": (jnp.tanh, x), "exp": (jnp.exp, x), "log": (jnp.log, p), "sqrt": (jnp.sqrt, p), "rsqrt": (jax.lax.rsqrt, p),
       "sin": (jnp.sin, x), "cos": (jnp.cos, x), "erf_inv": (jax.scipy.special.erfinv, u), "logistic": (jax.nn.sigmoid, x),
       "pow1.5": (lambda v: v ** 1.5, p), "atan2": (lambda v: jnp.arctan2(v, 1.3), x)}
for name, (f, a) in ops.items():
    r = {on: np.asarray(jax.jit(f).lower(a).compile(compiler_options={"xla_cpu_use_fusion_emitters": on})(a)) for on in (True, False)}
    ulp = np.abs(r[True].astype(np.float64) - r[False]) / np.spacing(np.abs(r[False]).astype(np.float32)).astype(np.float64).clip(1e-45)
    print(f"{name:9s} max {ulp.max():10.1f} ulp, mean signed diff {np.mean(r[True].astype(np.float64) - r[False]):+.2e}, differing {np.mean(r[True] != r[False]):.3f}")

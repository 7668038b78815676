import jax, jax.numpy as jnp, numpy as np
from asp_jax.curricula.vds import choose
B, N = 20, 64
key = jax.random.PRNGKey(0)
def f(keys, scores):
    return jax.vmap(choose)(keys, scores)
keys = jax.random.split(key, B)
scores = jax.random.uniform(jax.random.PRNGKey(1), (B, N)) ** 4
outs = {}
for on in (True, False):
    c = jax.jit(f).lower(keys, scores).compile(compiler_options={"xla_cpu_use_fusion_emitters": on})
    outs[on] = np.asarray(c(keys, scores))
print("on ", outs[True]); print("off", outs[False]); print("equal", (outs[True] == outs[False]).all())
# distribution check over many keys, one score row
many = jax.random.split(jax.random.PRNGKey(2), 20000)
row = jnp.broadcast_to(scores[0], (20000, N))
for on in (True, False):
    c = jax.jit(f).lower(many, row).compile(compiler_options={"xla_cpu_use_fusion_emitters": on})
    idx = np.asarray(c(many, row))
    freq = np.bincount(idx, minlength=N) / len(idx)
    p = np.asarray(scores[0] / scores[0].sum())
    print(on, "max |freq - p|", np.abs(freq - p).max().round(4), "corr", np.corrcoef(freq, p)[0, 1].round(3))

import jax, jax.numpy as jnp, numpy as np
from asp_jax import config as C
from asp_jax.envs import make_from_config
cfg = C.load("docs/data/ur3e_sparse_vds_4000ep_2026-12-24/config.yaml")
env = make_from_config(cfg.env)
B, T = 16, 150
keys = jax.random.split(jax.random.PRNGKey(0), B)
acts = jax.random.uniform(jax.random.PRNGKey(1), (T, B, env.action_dim), minval=-1, maxval=1)
def roll(keys, acts):
    s = jax.vmap(env.reset)(keys)
    def body(s, a):
        s = jax.vmap(env.step)(s, a)
        return s, s
    return jax.lax.scan(body, s, acts)[1]
res = {}
for on in (True, False):
    c = jax.jit(roll).lower(keys, acts).compile(compiler_options={"xla_cpu_use_fusion_emitters": on})
    res[on] = c(keys, acts)
# trajectory divergence
d = np.abs(np.asarray(res[True].obs) - np.asarray(res[False].obs)).reshape(T, -1).max(1)
print("obs max |on-off| by step:", " ".join(f"{t}:{d[t]:.1e}" for t in [0,1,2,5,10,20,40,60,100,149]))
# one-step error from identical states (the 'on' trajectory's states)
states = jax.tree.map(lambda x: x.reshape((T * B,) + x.shape[2:]), res[True])
a1 = acts.reshape(T * B, -1)
step = lambda s, a: jax.vmap(env.step)(s, a)
one = {on: jax.jit(step).lower(states, a1).compile(compiler_options={"xla_cpu_use_fusion_emitters": on})(states, a1) for on in (True, False)}
for f in ["obs", "reward"]:
    x, y = np.asarray(getattr(one[True], f)), np.asarray(getattr(one[False], f))
    print("one step", f, "max |on-off|", np.abs(x - y).max(), "mean signed", (x - y).mean(), "scale", np.abs(x).mean())
leaves_on = jax.tree_util.tree_leaves_with_path(one[True]); leaves_off = jax.tree.leaves(one[False])
for (p, x), y in zip(leaves_on, leaves_off):
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype.kind == "f" and x.size:
        print(jax.tree_util.keystr(p), x.shape, "max", np.abs(x - y).max(), "rel", np.abs(x - y).max() / (np.abs(x).max() + 1e-30))

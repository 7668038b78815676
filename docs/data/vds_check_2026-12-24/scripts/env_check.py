import jax, jax.numpy as jnp, numpy as np
from asp_jax import config as C
from asp_jax.envs import make_from_config
cfg = C.load("docs/data/ur3e_sparse_vds_4000ep_2026-12-24/config.yaml")
env = make_from_config(cfg.env)
B, T = 16, 60
keys = jax.random.split(jax.random.PRNGKey(0), B)
acts = jax.random.uniform(jax.random.PRNGKey(1), (T, B, env.action_dim), minval=-1, maxval=1)
def roll(keys, acts):
    s = jax.vmap(env.reset)(keys)
    def body(s, a):
        s = jax.vmap(env.step)(s, a)
        return s, (s.obs, s.reward, s.done)
    return jax.lax.scan(body, s, acts)[1]
res = {}
for on in (True, False):
    c = jax.jit(roll).lower(keys, acts).compile(compiler_options={"xla_cpu_use_fusion_emitters": on})
    res[on] = [np.asarray(x) for x in c(keys, acts)]
for name, a, b in zip(["obs", "reward", "done"], res[True], res[False]):
    print(name, "max |on - off|", float(np.max(np.abs(a - b))), "at step", int(np.argmax(np.abs(a - b).reshape(T, -1).max(1) > 1e-4)) if np.max(np.abs(a-b))>1e-4 else "-")

import jax, jax.numpy as jnp, numpy as np
from asp_jax import config as C
from asp_jax.agents import td3
cfg = C.load("docs/data/ur3e_sparse_vds_4000ep_2026-12-24/config.yaml")
spec = td3.from_config(cfg.td3, 19 + 3, 5)
st = td3.init(spec, jax.random.PRNGKey(0))
k = jax.random.split(jax.random.PRNGKey(1), 6)
n = spec.batch_size
batch = td3.Transition(obs=jax.random.normal(k[0], (n, 22)), action=jax.random.uniform(k[1], (n, 5), minval=-1, maxval=1),
                       reward=(jax.random.uniform(k[2], (n,)) < 0.1).astype(jnp.float32), next_obs=jax.random.normal(k[3], (n, 22)),
                       terminal=jax.random.uniform(k[4], (n,)) < 0.1)
def steps(st):
    def body(s, kk):
        s, m = td3.update(spec, s, batch, kk)
        return s, m["critic_loss"]
    return jax.lax.scan(body, st, jax.random.split(k[5], 200))
res = {}
for on in (True, False):
    c = jax.jit(steps).lower(st).compile(compiler_options={"xla_cpu_use_fusion_emitters": on})
    res[on] = c(st)
a, b = res[True], res[False]
la, lb = np.asarray(a[1]), np.asarray(b[1])
print("loss first 3 on/off", la[:3], lb[:3]); print("loss last on/off", la[-1], lb[-1])
d = jax.tree.map(lambda x, y: float(jnp.max(jnp.abs(x - y))), a[0].actor_params, b[0].actor_params)
print("actor max diff", max(jax.tree.leaves(d)))
q = lambda s: td3.q_values(spec, s, batch.obs, td3.act(spec, s, batch.obs))
print("Q mean on/off", float(q(a[0]).mean()), float(q(b[0]).mean()), "std-of-twins mean", float(jnp.std(q(a[0]),0).mean()), float(jnp.std(q(b[0]),0).mean()))

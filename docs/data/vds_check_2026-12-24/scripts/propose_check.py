import jax, jax.numpy as jnp, numpy as np
from asp_jax import config as C
from asp_jax.program import Program
from asp_jax.curricula.vds import disagreement
cfg = C.load("docs/data/ur3e_sparse_vds_4000ep_2026-12-24/config.yaml")
prog = Program.build(cfg)
st = prog.init(jnp.int32(0))
env, B = prog.env, prog.num_envs
t = prog.teacher
# perturb Bob's critics so the twins disagree (a fresh init already does)
key = jax.random.PRNGKey(3)
k1, k2, k3, k4 = jax.random.split(key, 4)
inits = jax.vmap(env.sample_init)(jax.random.split(k1, B))
rg = jax.vmap(env.sample_goal)(jax.random.split(k2, B))
rk = jax.random.split(k3, B)
def prop(bob):
    g, _, _ = t.propose(None, bob, None, inits, rg, rk, k4)
    s0 = jax.vmap(lambda k, q, g: env.reset(k, init=q, goal=g))(rk, inits, rg)
    cand = jax.vmap(env.sample_goal)(jax.random.split(k4, 64))
    d = disagreement(prog.bob_spec, bob, s0.obs[0], cand)
    return g, d, cand, s0.obs
res = {}
for on in (True, False):
    c = jax.jit(prop).lower(st.bob).compile(compiler_options={"xla_cpu_use_fusion_emitters": on})
    res[on] = [np.asarray(x) for x in c(st.bob)]
for name, a, b in zip(["goals", "disagreement", "candidates", "s0.obs"], res[True], res[False]):
    print(name, "max |on - off|", float(np.max(np.abs(a - b))), "max |on|", float(np.max(np.abs(a))))

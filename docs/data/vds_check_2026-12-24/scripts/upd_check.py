"""From a VDS seed trained 75 iterations (emitters off): Bob's minibatch sampling and his TD3 updates compiled on and off."""
import os, pickle, time
import jax, jax.numpy as jnp, numpy as np
from asp_jax import config as C
from asp_jax.program import Program, to_td3_batch
from asp_jax.agents import td3
cfg = C.load("docs/data/ur3e_sparse_vds_4000ep_2026-12-24/config.yaml")
prog = Program.build(cfg)
P = "/tmp/vds_seed10_state75.pkl"
st0 = prog.init(jnp.int32(10))
if os.path.exists(P):
    st = jax.tree.unflatten(jax.tree.structure(st0), pickle.load(open(P, "rb")))
else:
    run_k = jax.jit(lambda s: jax.lax.scan(prog.iteration, s, None, length=75)[0]).lower(st0).compile(
        compiler_options={"xla_cpu_use_fusion_emitters": False})
    st = run_k(st0)
    pickle.dump([np.asarray(x) for x in jax.tree.leaves(st)], open(P, "wb"))
OPT = lambda on: {"xla_cpu_use_fusion_emitters": on}
def md(a, b):
    return max(float(np.max(np.abs(np.asarray(x, np.float64) - np.asarray(y)))) for x, y in zip(jax.tree.leaves(a), jax.tree.leaves(b)) if np.asarray(x).size)
key = jax.random.PRNGKey(7)
# (a) sampling
samp = lambda k: prog.sample_minibatch(st.buffer, st.teacher, k)
r = {on: jax.jit(samp).lower(key).compile(compiler_options=OPT(on))(key) for on in (True, False)}
print("(a) minibatch idx differing:", int((np.asarray(r[True][1]) != np.asarray(r[False][1])).sum()), "rows max|on-off|", md(r[True][0], r[False][0]))
# (b) N updates on the same pre-sampled batches
NMAX = 300
keys = jax.random.split(key, NMAX)
batches = jax.jit(jax.vmap(lambda k: to_td3_batch(prog.sample_minibatch(st.buffer, st.teacher, jax.random.split(k)[0])[0])))(keys)
ukeys = jax.vmap(lambda k: jax.random.split(k)[1])(keys)
def nupd(bob, batches, ukeys):
    def body(b, x):
        bt, k = x
        b, m = td3.update(prog.bob_spec, b, bt, k)
        return b, m["critic_loss"]
    return jax.lax.scan(body, bob, (batches, ukeys))
for n in (1, 2, 5, 20, 100, 300):
    sl = jax.tree.map(lambda x: x[:n], (batches, ukeys))
    out = {on: jax.jit(nupd).lower(st.bob, *sl).compile(compiler_options=OPT(on))(st.bob, *sl) for on in (True, False)}
    print(f"(b) {n:4d} updates: params max|on-off| {md(out[True][0].actor_params, out[False][0].actor_params):.2e} (actor) "
          f"{md(out[True][0].critic_params, out[False][0].critic_params):.2e} (critic); losses {md(out[True][1], out[False][1]):.2e}", flush=True)

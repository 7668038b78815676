"""From a VDS seed trained 75 iterations (emitters off): the program's bob_updates (update blocks in a fori_loop
under a cond) compiled on and off, for n updates, and the same n updates as a scan of td3.update."""
import pickle
import jax, jax.numpy as jnp, numpy as np
from asp_jax import config as C
from asp_jax.program import Program, to_td3_batch
from asp_jax.agents import td3
PATH = "docs/data/ur3e_sparse_vds_4000ep_2026-12-24/config.yaml"
OPT = lambda on: {"xla_cpu_use_fusion_emitters": on}
def md(a, b):
    return max(float(np.max(np.abs(np.asarray(x, np.float64) - np.asarray(y)))) for x, y in zip(jax.tree.leaves(a), jax.tree.leaves(b)) if np.asarray(x).size)
base = Program.build(C.load(PATH))
st = jax.tree.unflatten(jax.tree.structure(base.init(jnp.int32(10))), pickle.load(open("/tmp/vds_seed10_state75.pkl", "rb")))  # written by upd_check.py
key = jax.random.PRNGKey(7)
for tf in (0.1, 1.0, 15.0, 75.0):
    prog = Program.build(C.load(PATH, [f"td3.train_freq={tf}"]))
    f = lambda bob, buf, t, k: prog.bob_updates(bob, buf, t, k, jnp.int32(3000), jnp.float32(tf))
    out = {on: jax.jit(f).lower(st.bob, st.buffer, st.teacher, key).compile(compiler_options=OPT(on))(st.bob, st.buffer, st.teacher, key) for on in (True, False)}
    # reference: n td3.update calls with the same keys (the general loop's sampling)
    n = int(out[False][2]["td3_updates"])
    def ref(bob, buf, t, k):
        def body(i, b):
            k_s, k_u = jax.random.split(jax.random.fold_in(k, i))
            rows, _ = prog.sample_minibatch(buf, t, k_s)
            return td3.update(prog.bob_spec, b, to_td3_batch(rows), k_u)[0]
        return jax.lax.fori_loop(0, n, body, bob)
    r = {on: jax.jit(ref).lower(st.bob, st.buffer, st.teacher, key).compile(compiler_options=OPT(on))(st.bob, st.buffer, st.teacher, key) for on in (True, False)}
    print(f"n={n:5d} static={prog.static_updates}: bob_updates on vs off {md(out[True][0], out[False][0]):.2e}; "
          f"ref on vs off {md(r[True], r[False]):.2e}; bob_updates vs ref: off {md(out[False][0].actor_params, r[False].actor_params):.2e}, "
          f"on {md(out[True][0].actor_params, r[True].actor_params):.2e}", flush=True)

"""One VDS seed trained K iterations (emitters off), then one iteration compiled on and off from that same state."""
import sys, time
import jax, jax.numpy as jnp, numpy as np
from asp_jax import config as C
from asp_jax.program import Program
K = int(sys.argv[1]) if len(sys.argv) > 1 else 75
cfg = C.load("docs/data/ur3e_sparse_vds_4000ep_2026-12-24/config.yaml")
prog = Program.build(cfg)
st = prog.init(jnp.int32(10))
t0 = time.time()
run_k = jax.jit(lambda s: jax.lax.scan(prog.iteration, s, None, length=K)[0]).lower(st).compile(
    compiler_options={"xla_cpu_use_fusion_emitters": False})
st = run_k(st); jax.block_until_ready(st)
print(f"trained {K} iterations ({K*20} episodes) in {time.time()-t0:.0f} s", flush=True)
res = {}
for on in (True, False):
    c = jax.jit(prog.iteration).lower(st).compile(compiler_options={"xla_cpu_use_fusion_emitters": on})
    res[on] = c(st)
def cmp(prefix, a, b):
    for (p, x), y in zip(jax.tree_util.tree_leaves_with_path(a), jax.tree.leaves(b)):
        x, y = np.asarray(x), np.asarray(y)
        if x.size == 0: continue
        if x.dtype.kind in "fc":
            d = np.abs(x.astype(np.float64) - y); m = np.abs(x).max()
            print(f"{prefix}{jax.tree_util.keystr(p)} {x.shape} max|on-off| {d.max():.2e} rel {d.max()/(m+1e-30):.2e}")
        else:
            print(f"{prefix}{jax.tree_util.keystr(p)} {x.shape} differing {int((x != y).sum())} of {x.size}")
(s_on, m_on), (s_off, m_off) = res[True], res[False]
cmp("metrics", m_on, m_off)
cmp("bob", s_on.bob, s_off.bob)
print("success on/off", np.asarray(m_on["success"]).astype(int), np.asarray(m_off["success"]).astype(int))

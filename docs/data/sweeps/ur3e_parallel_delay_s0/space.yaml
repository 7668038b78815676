# Issue 42's search, Bob's policy delay (the fast config's is 2): the same protocol and seeds as
# configs/sweeps/ur3e_parallel.yaml (its reference trial is the comparison), three replicates:
# JAX_COMPILATION_CACHE_DIR=$(mktemp -d) asp-jax sweep configs/ur3e_sparse_her_fast.yaml \
#   --space configs/sweeps/ur3e_parallel_delay.yaml --seeds-per-trial 5 --objective time --target 0.8 \
#   --stop-at-target --budget-s 330 --set train.seed=0 --out docs/data/sweeps/ur3e_parallel_delay_s0
- {td3.policy_delay: 1}   # the actor every update (DDPG's rate, with TD3's twin critics and smoothing)
- {td3.policy_delay: 5}   # every fifth (50 updates per episode stay whole blocks)

# Issue 42's search, CrossQ-style training of Bob's critics (td3.crossq: batch renormalisation, no target
# networks, the joint forward pass of current and next states; its warm-up of 10,000 plain batch-norm updates
# ends at episode 200 of the fast config's 50 updates per episode): the same protocol and seeds as
# configs/sweeps/ur3e_parallel.yaml (its reference trial is the comparison), three replicates:
# JAX_COMPILATION_CACHE_DIR=$(mktemp -d) asp-jax sweep configs/ur3e_sparse_her_fast.yaml \
#   --space configs/sweeps/ur3e_parallel_crossq.yaml --seeds-per-trial 5 --objective time --target 0.8 \
#   --stop-at-target --budget-s 330 --set train.seed=0 --out docs/data/sweeps/ur3e_parallel_crossq_s0
# (and --set train.seed=5, 10 into _s5, _s10). Ran 2026-12-24: docs/data/sweeps/ur3e_parallel_crossq_s{0,5,10}.
- {td3.crossq: true}                                        # CrossQ on top of the fast config
- {td3.crossq: true, td3.obs_norm: true, td3.n_step: 3}     # CrossQ on top of the winner

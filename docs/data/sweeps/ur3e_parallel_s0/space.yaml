# Issue 42's search: each of Bob's learner options alone on top of the fast config, 5 seeds per trial (0-4,
# the fast config's own), time to mean evaluation success 0.8 from launch with an empty compilation cache
# (compile included), each trial stopped at the target or after 330 s:
# JAX_COMPILATION_CACHE_DIR=$(mktemp -d) asp-jax sweep configs/ur3e_sparse_her_fast.yaml \
#   --space configs/sweeps/ur3e_parallel.yaml --seeds-per-trial 5 --objective time --target 0.8 \
#   --stop-at-target --budget-s 330 --out docs/data/sweeps/ur3e_parallel
- {}                                           # the fast config as it is (the reference)
- {td3.n_step: 3}                              # n-step returns, recomputed under HER relabelling
- {td3.critic_layernorm: true}                 # LayerNorm in the critics (FastTD3)
- {td3.obs_norm: true}                         # running observation / goal normalisation
- {td3.num_atoms: 51}                          # C51 critic on [-20, 0] (FastTD3's distributional critic)
- {td3.batch_size: 256, td3.train_freq: 16}    # larger batches, fewer updates (the same rows per episode)
- {td3.tau: 0.02}                              # faster target networks

# Issue 42's search: Bob's learner options on top of the fast config, each alone, then the two best
# together (trials 7, 8); 5 seeds per trial, time to mean evaluation success 0.8 from the trial's start
# with an empty compilation cache (compile included), each trial stopped at the target or after 330 s.
# Three replicates, seeds 0-4, 5-9 and 10-14 (--set train.seed=0|5|10; results in bench/README.md):
# JAX_COMPILATION_CACHE_DIR=$(mktemp -d) asp-jax sweep configs/ur3e_sparse_her_fast.yaml \
#   --space configs/sweeps/ur3e_parallel.yaml --seeds-per-trial 5 --objective time --target 0.8 \
#   --stop-at-target --budget-s 330 --set train.seed=5 --out docs/data/sweeps/ur3e_parallel_s5
- {}                                                      # the fast config as it is (the reference)
- {td3.n_step: 3}                                         # n-step returns, recomputed under HER relabelling
- {td3.critic_layernorm: true}                            # LayerNorm in the critics (FastTD3)
- {td3.obs_norm: true}                                    # running observation / goal normalisation
- {td3.num_atoms: 51, td3.v_min: 0.0, td3.v_max: 1.0}     # C51 critic (FastTD3's); returns lie in [0, 1]
- {td3.batch_size: 256, td3.train_freq: 16}               # larger batches, fewer updates (about the same rows)
- {td3.tau: 0.02}                                         # faster target networks
- {td3.obs_norm: true, td3.n_step: 3}                     # the two best of seeds 0-4 together
- {td3.obs_norm: true, td3.n_step: 3, td3.critic_layernorm: true}

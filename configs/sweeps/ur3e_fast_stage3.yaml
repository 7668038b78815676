# Search, stage 3 of the fast recipe (issue 17): one factor at a time against the thesis config (trial 0),
# 2 seeds per trial, 1,500 episodes, ranked by time to 0.8 (else best success):
# asp-jax sweep configs/ur3e_sparse_her.yaml --space configs/sweeps/ur3e_fast_stage3.yaml \
#   --seeds-per-trial 2 --objective time --target 0.8 --stop-at-target \
#   --set train.checkpoint_every=0 --set train.episodes=1500
- {}
- {td3.hidden: 128}
- {td3.tau: 0.05}
- {td3.gamma: 0.95}

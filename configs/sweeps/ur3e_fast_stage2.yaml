# Search space, stage 2 of the fast recipe (issue 17): network width x discount at the thesis's update
# budget (batch 64, 50 updates per episode). Trial 0 is the thesis config itself, measured alongside.
# asp-jax sweep configs/ur3e_sparse_her.yaml --space configs/sweeps/ur3e_fast_stage2.yaml --grid \
#   --seeds-per-trial 5 --objective time --target 0.8 --stop-at-target --budget-s 300 \
#   --set train.checkpoint_every=0 --set train.episodes=5000
td3.hidden: {choice: [256, 128]}
td3.gamma: {choice: [0.99, 0.95]}

# Search space, stage 1 of the fast recipe (issue 17): batch size x updates per episode at [256, 256].
# asp-jax sweep configs/ur3e_sparse_her.yaml --space configs/sweeps/ur3e_fast_stage1.yaml --grid \
#   --seeds-per-trial 5 --objective time --target 0.8 --stop-at-target --budget-s 330 \
#   --set train.checkpoint_every=0 --set train.episodes=5000
td3.batch_size: {choice: [256, 1024]}
td3.train_freq: {choice: [2, 5, 10]}

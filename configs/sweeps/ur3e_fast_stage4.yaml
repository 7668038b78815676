# Search, stage 4 of the fast recipe (issue 17): stage 3's two winners together ([128, 128], gamma 0.95),
# then the action penalty and fewer / larger updates on top; 2 seeds (0, 1: the thesis config's two late
# seeds), 1,500 episodes:
# asp-jax sweep configs/ur3e_sparse_her.yaml --space configs/sweeps/ur3e_fast_stage4.yaml \
#   --seeds-per-trial 2 --objective time --target 0.8 --stop-at-target \
#   --set train.checkpoint_every=0 --set train.episodes=1500
- {td3.hidden: 128, td3.gamma: 0.95}
- {td3.hidden: 128, td3.gamma: 0.95, td3.action_l2: 1.0}
- {td3.hidden: 128, td3.gamma: 0.95, td3.train_freq: 25}
- {td3.hidden: 128, td3.gamma: 0.95, td3.train_freq: 25, td3.batch_size: 128}

# The short HER-only sweep that picks the maze's one Bob (issue 40; docs/preregistration/maze.md): exploration
# noise x discount on configs/maze_her.yaml, 3 seeds per trial (the same seeds 0-2 for every trial), 1,000
# episodes, ranked by the mean evaluation success over the last 3 evaluations (objective final).
#   asp-jax sweep configs/maze_her.yaml --space configs/sweeps/maze_her.yaml --grid --seeds-per-trial 3 \
#     --set train.episodes=1000 --set train.checkpoint_every=0 --out runs/sweep-maze_her
td3.expl_noise: {choice: [0.2, 0.4]}
td3.gamma: {choice: [0.98, 0.99]}

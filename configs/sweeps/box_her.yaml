# The short HER-only sweep that picks the box task's one Bob (issue 40 (a); docs/preregistration/box.md):
# exploration noise x discount on configs/box_her.yaml, 3 seeds per trial (seeds 0-2 for every trial), 1,000
# episodes, ranked by the mean evaluation success over the last 3 evaluations (objective final).
#   asp-jax sweep configs/box_her.yaml --space configs/sweeps/box_her.yaml --grid --seeds-per-trial 3 \
#     --set train.episodes=1000 --out runs/sweep-box_her
td3.expl_noise: {choice: [0.2, 0.4]}
td3.gamma: {choice: [0.95, 0.98]}

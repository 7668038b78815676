# The short HER-only sweep that picks the near-base task's one Bob (issue 40 (b); docs/preregistration/near_base.md):
# exploration noise x discount on configs/near_base_her.yaml, 3 seeds per trial (seeds 0-2 for every trial), 1,000
# episodes, ranked by the mean evaluation success over the last 3 evaluations (objective final).
#   asp-jax sweep configs/near_base_her.yaml --space configs/sweeps/near_base_her.yaml --grid --seeds-per-trial 3 \
#     --set train.episodes=1000 --out runs/sweep-near_base_her
td3.expl_noise: {choice: [0.2, 0.4]}
td3.gamma: {choice: [0.95, 0.98]}

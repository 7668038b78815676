# Issue 40 (b), the reference row of docs/preregistration/near_base.md: the UR3e reach from home with uniform goals
# and a hard region, the goals within 0.3 m of the base (asp_jax/envs/ur3e/task.py), evaluated on the
# task's fixed 50 goals (10 near the base) from home. Bob: the fast recipe (configs/ur3e_sparse_her_fast.yaml:
# [128, 128], lr 0.001, batch 64, 50 updates per episode, 200 steps) with the exploration noise and discount of
# the HER-only sweep (configs/sweeps/near_base_her.yaml). Every other row of the pre-registration changes only
# `curriculum` (and adds `ppo`, where there is an Alice).
name: near_base_her
env: {name: ur3e, reward: sparse, init: home, goal_sampler: uniform, hard_region: near_base}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.95,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 50, train_freq_unit: episode}
curriculum:
  name: her
  her: {strategy: future, k: 4}
train: {episodes: 2000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 50, checkpoint_every: 0}

# Thesis §7.3.3 (Fig. 7.8), Table 7.2: UR3e, sparse reward, HER (TD3, future strategy, 4 relabelled goals),
# learning rates 0.001, noise 0.4, 50 updates per episode, batch 64. Table 7.2 gives no network size (its other
# values are "set to their default values"); we use [256, 256] (SB3's TD3 default is [400, 300]).
name: ur3e_sparse_her
env: {name: ur3e, reward: sparse, init: random, goal_sampler: spherical}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.99,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 256, max_steps: 200,
      train_freq: 50, train_freq_unit: episode}
# HER as the thesis's Stable Baselines buffer: a relabelled transition keeps its stored termination (issue 18).
# The runs published before 2026-12-17 (docs/data/ur3e_sparse_her, the race's asp_jax thesis rows) ran with
# --set curriculum.her.terminal=success (terminal where the relabelled goal is reached).
curriculum:
  name: her
  her: {strategy: future, k: 4, terminal: stored}
train: {episodes: 10000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

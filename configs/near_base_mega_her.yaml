# Issue 40 (b), a pre-registered row (docs/preregistration/near_base.md): MEGA + HER (the UR3e's bandwidth, configs/ur3e_sparse_mega.yaml).
# Everything else is configs/near_base_her.yaml: the same task, evaluation, length and Bob.
name: near_base_mega_her
env: {name: ur3e, reward: sparse, init: home, goal_sampler: uniform, hard_region: near_base}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.95,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 50, train_freq_unit: episode}
curriculum:
  name: mega
  hindsight: true
  her: {strategy: future, k: 4}
  mega: {candidates: 64, kde_samples: 256, bandwidth: 0.05}
train: {episodes: 2000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 50, checkpoint_every: 0}

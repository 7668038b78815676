# Issue 40 (a), a pre-registered row (docs/preregistration/box.md): the near-base task's best curriculum by that
# pre-registration's rule (no row beat HER there; this one has the highest mean hard-region success, 0.88 against
# HER's 0.78): HER with goals weighted by Bob's recent failure per grid cell (the thesis's suggestion, §7.4.2).
# Everything else is configs/box_her.yaml: the same task, evaluation, length and Bob.
name: box_her_focus
env: {name: ur3e, reward: sparse, init: home, goal_sampler: uniform, hard_region: box}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.95,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 50, train_freq_unit: episode}
curriculum:
  name: her_focus
  her: {strategy: future, k: 4}
  her_focus: {candidates: 8, floor: 0.2, decay: 0.9}
train: {episodes: 2000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 50, checkpoint_every: 0}

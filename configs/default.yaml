# The default experiment (README's first command, ~5 min on 2 CPU cores): hindsight experience replay
# (future strategy, k = 4, as Table 7.2) for Bob on the 2-D point mass from random initial states, sparse
# reward, 5 seeds in one program. Bob: TD3 with Table 6.1's sizes, learning rates 0.001 (Table 7.2),
# exploration noise 0.2 and 20 updates per episode (the thesis's "updated" Bob, §6.5.2, at twice the rate).
# Measured here (2026-12-14, 2-core CPU, one host device per seed): eval success 0.86 +- 0.14 after 1000 episodes,
# 1.00 +- 0.00 from episode 1500 to 4000 (5 seeds); 4000 episodes in 4 min 19 s (compile cached).
name: default
env: {name: pointmass, dim: 2, init: random}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.2, batch_size: 64, buffer_size: 1000000, gamma: 0.99,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 100,
      train_freq: 20, train_freq_unit: episode}
curriculum:
  name: her
  her: {strategy: future, k: 4}
train: {episodes: 4000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

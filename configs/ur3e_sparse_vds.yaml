# Issue 20 (not in the thesis): UR3e, sparse reward, value-disagreement sampling (Zhang, Abbeel & Pinto 2020): each slot's goal drawn from 64 target-space goals in proportion to the disagreement of Bob's twin critics.
# Bob, the env and the evaluation are those of configs/ur3e_sparse_random.yaml (Table B.4), so the teacher is
# the only difference from the random-goal control.
name: ur3e_sparse_vds
env: {name: ur3e, reward: sparse, init: random, goal_sampler: spherical}
td3: {actor_lr: 0.000740, critic_lr: 0.001, expl_noise: 0.280, batch_size: 32, buffer_size: 1000000, gamma: 0.99,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 512, max_steps: 250,
      train_freq: 76, train_freq_unit: episode, uniform_target_noise: true}
curriculum:
  name: vds
  vds: {candidates: 64}
train: {episodes: 10000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

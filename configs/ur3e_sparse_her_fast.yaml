# The fast recipe (issue 17): the thesis's task and evaluation (Fig. 7.8: UR3e, sparse reward, random initial
# states, Bob's 200 steps, success within 0.05 m, 20 spherical goals from home every 100 episodes) and its HER
# learner (Table 7.2: future, k = 4, lr 0.001, noise 0.4, 50 updates per episode, batch 64) with two changes
# found by asp-jax sweep (configs/sweeps/ur3e_fast_stage*.yaml; search and result in bench/README.md,
# "Time to success"): Bob's networks [128, 128] instead of [256, 256] (3.7x fewer FLOPs per update) and
# discount 0.95 instead of 0.99. Checkpoints only at the end (a 5-seed checkpoint holds ~0.9 GB of replay).
name: ur3e_sparse_her_fast
env: {name: ur3e, reward: sparse, init: random, goal_sampler: spherical}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.95,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 50, train_freq_unit: episode}
curriculum:
  name: her
  her: {strategy: future, k: 4}
train: {episodes: 3000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20, checkpoint_every: 0}

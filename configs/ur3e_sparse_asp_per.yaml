# Issue 20, the thesis's proposal of §7.4 and §8 (never run in the thesis): UR3e, sparse reward, ASP with Bob's
# replay prioritized by TD error (Schaul et al. 2016, proportional: alpha 0.6, beta 0.4) and biased towards
# the most recent experiences (a quarter of each minibatch from the newest 20,000 transitions, ~100 episodes).
# Everything else is configs/ur3e_sparse_asp.yaml (Table B.5), so the replay is the only difference.
name: ur3e_sparse_asp_per
env: {name: ur3e, reward: sparse, init: random, goal_sampler: spherical}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, gamma: 0.99, gae_lambda: 0.95,
      vf_coef: 0.5, ent_coef: 0.000827, hidden: 128, max_steps: 150, shared_trunk: true}
td3: {actor_lr: 0.000667, critic_lr: 0.001, expl_noise: 0.350, batch_size: 64, buffer_size: 1000000, gamma: 0.99,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 150,
      train_freq: 75, train_freq_unit: episode, uniform_target_noise: true,
      per_alpha: 0.6, per_beta: 0.4, per_recent: 0.25, per_recent_window: 20000}
curriculum:
  name: asp
  asp: {alice_reward: time, random_init: true, alice_updates: episode, stop_step: dropped}
train: {episodes: 10000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

# Issue 20, the thesis's proposal of §7.4 (never run in the thesis): UR3e, sparse reward, ASP with Alice's
# relabelled trajectories in a demonstration buffer of their own instead of Bob's replay (behavioural cloning),
# 8 of each 64-row minibatch from it, and an imitation loss on those rows with Nair et al.'s (2018) Q-filter.
# Everything else is configs/ur3e_sparse_asp_bc.yaml (Table B.6), so the use of Alice's trajectories is the
# only difference from ASP + BC.
name: ur3e_sparse_asp_demo
env: {name: ur3e, reward: sparse, init: random, goal_sampler: spherical}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, gamma: 0.99, gae_lambda: 0.95,
      vf_coef: 0.5, ent_coef: 0.00358, hidden: 128, max_steps: 100, shared_trunk: true}
td3: {actor_lr: 0.000745, critic_lr: 0.001, expl_noise: 0.380, batch_size: 64, buffer_size: 1000000, gamma: 0.99,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 95, train_freq_unit: episode, uniform_target_noise: true, bc_coef: 1.0, q_filter: true}
curriculum:
  name: asp
  asp: {alice_reward: time, random_init: true, demo_buffer: true, demo_buffer_size: 200000, demo_batch: 8,
    alice_updates: episode, stop_step: dropped}
train: {episodes: 10000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

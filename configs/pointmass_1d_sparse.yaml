# Thesis §6.5.1 (Fig. 6.2): 1-D point mass, ASP with Alice's sparse reward (eq. 6.1), Table 6.1.
name: pointmass_1d_sparse
env: {name: pointmass, dim: 1, init: home}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, gamma: 0.99, gae_lambda: 0.95,
      vf_coef: 0.5, ent_coef: 0.0, hidden: 128, max_steps: 100}
td3: {actor_lr: 0.0001, critic_lr: 0.001, expl_noise: 0.01, batch_size: 128, buffer_size: 1000000,
      gamma: 0.99, policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128,
      max_steps: 100, train_freq: 1, train_freq_unit: step}
curriculum: {name: asp, alice_reward: sparse}
train: {episodes: 400, num_envs: 10, seeds: 5, eval_every: 50, eval_goals: 20}

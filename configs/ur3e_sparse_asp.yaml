# Thesis §7.3 (Fig. 7.4), Table B.5: UR3e, sparse reward, ASP.
# Table 7.1 with the values of the random search (Appendix B); training from random initial states (§7.1),
# evaluation every 100 episodes on 20 goals from the quarter sphere, from the home pose.
# Thesis-faithful loop (issue 18): Alice's PPO update per episode, her STOP step not recorded (Algorithm 2),
# shared trunk (§5.1), the thesis's TD3 with uniform target noise (§5.3); with windowing, one window per seed (eq. 6.2).
# The vectorised variant (the earlier asp_jax results): --set curriculum.asp.alice_updates=iteration
# --set curriculum.asp.stop_step=recorded --set ppo.shared_trunk=false --set td3.uniform_target_noise=false.
name: ur3e_sparse_asp
env: {name: ur3e, reward: sparse, init: random, goal_sampler: spherical}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, gamma: 0.99, gae_lambda: 0.95,
      vf_coef: 0.5, ent_coef: 0.000827, hidden: 128, max_steps: 150, shared_trunk: true}
td3: {actor_lr: 0.000667, critic_lr: 0.001, expl_noise: 0.350, batch_size: 64, buffer_size: 1000000, gamma: 0.99,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 150,
      train_freq: 75, train_freq_unit: episode, uniform_target_noise: true}
curriculum:
  name: asp
  asp: {alice_reward: time, random_init: true, alice_updates: episode, stop_step: dropped}
train: {episodes: 10000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

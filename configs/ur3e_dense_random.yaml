# Thesis §7.2.1 (Fig. 7.1), Table B.1: UR3e, dense reward, random goals.
# Table 7.1 with the values of the random search (Appendix B); training from random initial states (§7.1),
# evaluation every 100 episodes on 20 goals from the quarter sphere, from the home pose.
# Thesis-faithful (issue 18): the thesis's own TD3, with its uniform target noise (§5.3).
name: ur3e_dense_random
env: {name: ur3e, reward: dense, init: random, goal_sampler: spherical}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, gamma: 0.99, gae_lambda: 0.95,
      vf_coef: 0.5, ent_coef: 0.0, hidden: 128, max_steps: 100}
td3: {actor_lr: 0.000870, critic_lr: 0.001, expl_noise: 0.380, batch_size: 128, buffer_size: 1000000, gamma: 0.99,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 512, max_steps: 200,
      train_freq: 55, train_freq_unit: episode, uniform_target_noise: true}
curriculum: {name: random}
train: {episodes: 10000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

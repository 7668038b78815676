# Issue 20, the thesis's proposal of §7.4 (never run in the thesis): UR3e, sparse reward, ASP with four Alices
# kept apart by Stein variational policy gradient (Liu et al. 2017), 5 of the 20 slots each, updating together.
# SVPG needs Alice's update per iteration (the vectorised one); everything else is configs/ur3e_sparse_asp.yaml
# (Table B.5), whose like-for-like baseline is then --set curriculum.asp.alice_updates=iteration.
name: ur3e_sparse_asp_svpg
env: {name: ur3e, reward: sparse, init: random, goal_sampler: spherical}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, gamma: 0.99, gae_lambda: 0.95,
      vf_coef: 0.5, ent_coef: 0.000827, hidden: 128, max_steps: 150, shared_trunk: true}
td3: {actor_lr: 0.000667, critic_lr: 0.001, expl_noise: 0.350, batch_size: 64, buffer_size: 1000000, gamma: 0.99,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 150,
      train_freq: 75, train_freq_unit: episode, uniform_target_noise: true}
curriculum:
  name: asp
  asp: {alice_reward: time, random_init: true, num_alices: 4, alices: svpg, svpg_temperature: 1.0, alice_updates: iteration,
    stop_step: dropped}
train: {episodes: 10000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

# Issue 20, the thesis's proposal of §7.4 (never run in the thesis): the two Alices of Fig. 6.4
# (configs/pointmass_2d_two_alices.yaml) made aware of each other by Stein variational policy gradient
# (Liu et al. 2017): both play every iteration, 10 slots each, and update together, kept apart by the kernel.
# SVPG needs Alice's update per iteration (the vectorised one), so the like-for-like baseline is
# pointmass_2d_two_alices --set curriculum.asp.alice_updates=iteration; everything else is that config.
name: pointmass_2d_svpg
env: {name: pointmass, dim: 2, init: home}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, gamma: 0.99, gae_lambda: 0.95,
      vf_coef: 0.5, ent_coef: 0.0, hidden: 128, max_steps: 100, shared_trunk: true}
td3: {actor_lr: 0.0001, critic_lr: 0.001, buffer_size: 1000000, gamma: 0.99, policy_delay: 2,
      target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 100, expl_noise: 0.2, batch_size: 64, train_freq: 10, train_freq_unit: episode,
      uniform_target_noise: true}
curriculum:
  name: asp
  asp: {alice_reward: time, num_alices: 2, alices: svpg, svpg_temperature: 1.0, alice_updates: iteration,
    stop_step: dropped}
train: {episodes: 4000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

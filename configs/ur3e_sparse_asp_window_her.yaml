# Not in the thesis: the ASP + dynamic windowing run of Table B.7 (configs/ur3e_sparse_asp_window.yaml) with
# hindsight relabelling of Bob's minibatches (HER, future strategy, 4 relabelled goals, as Table 7.2).
# Alice proposes Bob's goals as in B.7; HER only changes which goals Bob's updates see.
# Every other value is B.7's.
# Thesis-faithful loop (issue 18): Alice's PPO update per episode, her STOP step not recorded (Algorithm 2),
# shared trunk (§5.1), the thesis's TD3 with uniform target noise (§5.3); with windowing, one window per seed (eq. 6.2).
# The vectorised variant (the earlier asp_jax results): --set curriculum.asp.alice_updates=iteration
# --set curriculum.asp.stop_step=recorded --set ppo.shared_trunk=false --set td3.uniform_target_noise=false --set curriculum.asp.window_per=slot.
name: ur3e_sparse_asp_window_her
env: {name: ur3e, reward: sparse, init: random, goal_sampler: spherical}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, gamma: 0.99, gae_lambda: 0.95,
      vf_coef: 0.5, ent_coef: 0.00108, hidden: 128, max_steps: 150, shared_trunk: true}
td3: {actor_lr: 0.000922, critic_lr: 0.001, expl_noise: 0.385, batch_size: 128, buffer_size: 1000000, gamma: 0.99,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 256, max_steps: 150,
      train_freq: 35, train_freq_unit: episode, uniform_target_noise: true}
curriculum:
  name: asp
  asp: {alice_reward: time, dynamic_window: true, random_init: true, alice_updates: episode, stop_step: dropped,
    window_per: seed}
  hindsight: true
  her: {strategy: future, k: 4}
train: {episodes: 10000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20}

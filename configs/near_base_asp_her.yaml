# Issue 40 (b), a pre-registered row (docs/preregistration/near_base.md): ASP + HER relabelling.
# Everything else is configs/near_base_her.yaml: the same task, evaluation, length and Bob; Alice is Table B.5's PPO (configs/ur3e_sparse_asp.yaml).
name: near_base_asp_her
env: {name: ur3e, reward: sparse, init: home, goal_sampler: uniform, hard_region: near_base}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, gamma: 0.99, gae_lambda: 0.95,
      vf_coef: 0.5, ent_coef: 0.000827, hidden: 128, max_steps: 150, shared_trunk: true}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.95,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 50, train_freq_unit: episode}
curriculum:
  name: asp
  hindsight: true
  her: {strategy: future, k: 4}
  asp: {alice_reward: time}
train: {episodes: 2000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 50, checkpoint_every: 0}

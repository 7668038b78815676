env:
  name: ur3e
  dim: 2
  reward: sparse
  init: random
  goal_sampler: spherical
  success_radius: 0.05
  hard_region: none
  physics: fast
ppo:
  lr: 0.001
  clip_eps: 0.2
  max_grad_norm: 0.5
  epochs: 10
  num_minibatches: 1
  gamma: 0.99
  gae_lambda: 0.95
  vf_coef: 0.5
  ent_coef: 0.0
  hidden: 128
  layers: 2
  shared_trunk: false
  max_steps: 100
  rollout_steps: 2048
  normalize_advantages: true
td3:
  algo: td3
  actor_lr: 0.001
  critic_lr: 0.001
  expl_noise: 0.4
  batch_size: 64
  buffer_size: 1000000
  gamma: 0.99
  tau: 0.005
  policy_delay: 2
  target_noise: 0.2
  target_noise_clip: 0.5
  uniform_target_noise: false
  critic_layernorm: false
  hidden: 256
  layers: 2
  max_steps: 200
  train_freq: 50.0
  train_freq_unit: episode
  learning_starts: 0
  max_grad_norm: 0.0
  action_l2: 0.0
  per_alpha: 0.0
  per_beta: 0.4
  per_eps: 1.0e-06
  per_recent: 0.0
  per_recent_window: 10000
  bc_coef: 0.0
  q_filter: true
curriculum:
  name: her
  hindsight: false
  her:
    strategy: future
    k: 4
    terminal: stored
train:
  episodes: 4000
  num_envs: 20
  seeds: 5
  seed: 0
  seed_ids:
  - 2
  - 3
  - 4
  agent: td3
  eval_every: 100
  eval_goals: 20
  checkpoint_every: 0
  updates_ratio: 1.0
  goal_grid_cells: 5
  cpu_fusion_emitters: auto
name: ur3e_sparse_her

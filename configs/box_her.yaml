# Issue 40 (a), the reference row of docs/preregistration/box.md: the UR3e reach from home with uniform goals
# and an open box on the table whose walls end an episode on contact; the hard region is its inside
# (asp_jax/envs/ur3e/task.py). Evaluated on the task's fixed 50 goals (10 inside the box) from home. Bob: the
# fast recipe (configs/ur3e_sparse_her_fast.yaml: [128, 128], lr 0.001, batch 64, 50 updates per episode, 200
# steps) with the exploration noise and discount of the HER-only sweep (configs/sweeps/box_her.yaml). The other
# row of the pre-registration changes only `curriculum` (and adds `ppo`, where there is an Alice).
name: box_her
env: {name: ur3e, reward: sparse, init: home, goal_sampler: uniform, hard_region: box}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.95,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 50, train_freq_unit: episode}
curriculum:
  name: her
  her: {strategy: future, k: 4}
train: {episodes: 2000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 50, checkpoint_every: 0}

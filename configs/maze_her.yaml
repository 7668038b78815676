# Issue 40 (c): HER (future, k = 4, Table 7.2) on the point-mass U-maze (asp_jax/envs/maze_task.py), sparse
# reward, training and evaluation from home (-1, -1) in the lower arm; evaluation on the task's fixed 50 goals,
# 10 of them in the hard subspace (the far end of the upper arm), every 100 episodes: metrics.csv's
# eval_success_hard and eval_success_easy. Bob: the 2-D point mass's HER recipe (configs/pointmass_2d_her.yaml)
# with a 200-step time limit (the hard goals are >= 95 moves from home), and the HER-only sweep's best
# exploration noise and discount (configs/sweeps/maze_her.yaml, docs/data/sweeps/maze_her: 0.4 and 0.98): the one
# Bob of every row of docs/preregistration/maze.md. Alice (the ASP rows): Table 6.1 with a 200-step limit.
name: maze_her
env: {name: maze, init: home}
ppo: {max_steps: 200}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.98,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 20, train_freq_unit: episode}
curriculum:
  name: her
  her: {strategy: future, k: 4}
train: {episodes: 2000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 50}

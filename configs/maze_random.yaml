# Issue 40 (c), a pre-registered row (docs/preregistration/maze.md): random goals, no relabelling (the control).
# Everything else is configs/maze_her.yaml: the same task, evaluation, length and Bob.
name: maze_random
env: {name: maze, init: home}
ppo: {max_steps: 200}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.98,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 20, train_freq_unit: episode}
curriculum: {name: random}
train: {episodes: 2000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 50}

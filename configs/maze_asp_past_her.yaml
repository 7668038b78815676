# Issue 40 (c), a pre-registered row (docs/preregistration/maze.md): ASP against past opponents (pool 4, a snapshot every 10 iterations, 20 % past Alices, 20 % past Bobs) + HER relabelling.
# Everything else is configs/maze_her.yaml: the same task, evaluation, length and Bob.
name: maze_asp_past_her
env: {name: maze, init: home}
ppo: {max_steps: 200}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.98,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 20, train_freq_unit: episode}
curriculum:
  name: asp_past
  hindsight: true
  her: {strategy: future, k: 4}
  asp_past: {alice_reward: time, pool_size: 4, snapshot_every: 10, past_alice_share: 0.2, past_bob_share: 0.2}
train: {episodes: 2000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 50}

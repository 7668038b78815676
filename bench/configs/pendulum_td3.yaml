# Learner validation only (python bench/validate_learners.py, bench/single_task.py); `asp-jax train` runs
# goal curricula and refuses it.
# Pendulum-v1 with TD3: RL Baselines3 Zoo's tuned Pendulum-v1 hyperparameters (20k steps, gamma 0.98,
# learning_starts 10k, N(0, 0.1) action noise, lr 1e-3, 1 update per step, SB3 defaults otherwise:
# batch 256, tau 0.005, policy delay 2, target noise 0.2 clipped at 0.5). Networks: 2 x 256 ReLU
# (thesis §5.3.3's TD3 size; the zoo uses [400, 300]); bench/validate_learners.py gives SB3 the same.
# 100 episodes of 200 steps per seed, one env per seed (as the zoo), evaluation every 10 episodes.
name: pendulum_td3
env: {name: pendulum}
td3: {algo: td3, actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.1, batch_size: 256, buffer_size: 200000,
      gamma: 0.98, tau: 0.005, policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5,
      hidden: 256, layers: 2, max_steps: 200, train_freq: 1, train_freq_unit: step, learning_starts: 10000}
single_task: {agent: td3}
train: {episodes: 100, num_envs: 1, seeds: 5, eval_every: 10, eval_goals: 20}

# Learner validation only (python bench/validate_learners.py, bench/single_task.py); `asp-jax train` runs
# goal curricula and refuses it.
# Pendulum-v1 with PPO: RL Baselines3 Zoo's tuned Pendulum-v1 hyperparameters (4 envs x 1024 steps per
# rollout, minibatches of 64 (4096 / 64 = 64 per epoch), 10 epochs, gamma 0.9, GAE 0.95, lr 1e-3, clip
# 0.2, no entropy bonus, 1e5 env steps) *without* the zoo's gSDE exploration, which we do not have:
# plain state-independent Gaussian noise (log-std initialised at 0) as the thesis's PPO. SB3 defaults
# otherwise (vf_coef 0.5, grad-norm 0.5, normalised advantages). Networks: separate 2 x 64 ReLU MLPs
# for the mean and the value (SB3's MlpPolicy sizes; ReLU as the thesis). 500 episodes of 200 steps
# per seed (rounded up to whole 4096-step rollouts), evaluation every 100 episodes.
name: pendulum_ppo
env: {name: pendulum}
ppo: {lr: 0.001, clip_eps: 0.2, max_grad_norm: 0.5, epochs: 10, num_minibatches: 64, gamma: 0.9,
      gae_lambda: 0.95, vf_coef: 0.5, ent_coef: 0.0, hidden: 64, layers: 2, max_steps: 200,
      normalize_advantages: true}
single_task: {agent: ppo, rollout_steps: 1024}
train: {episodes: 500, num_envs: 4, seeds: 5, eval_every: 100, eval_goals: 20}

# The fast recipe (configs/ur3e_sparse_her_fast.yaml: Fig. 7.8's task and evaluation, Table 7.2's HER learner
# with Bob's networks [128, 128] and discount 0.95) with the two learner options of issue 42's search that
# cut the episodes to mean evaluation success 0.8 most (configs/sweeps/ur3e_parallel.yaml, three replicates
# of 5 seeds; table and full-length runs in bench/README.md, "Bob's learner options"):
# - td3.obs_norm: Bob's observations and goals normalised by running statistics kept in his state;
# - td3.n_step: 3, n-step returns recomputed for each relabelled goal, stopping at a success.
# env.physics: chain (issue 39): every physics substep by the chain solver, no MJX in the program, so the
# program compiles in ~16 s instead of ~30 s (bench/README.md, "Compile time"); the same physics to float32.
name: ur3e_sparse_her_parallel
env: {name: ur3e, reward: sparse, init: random, goal_sampler: spherical, physics: chain}
td3: {actor_lr: 0.001, critic_lr: 0.001, expl_noise: 0.4, batch_size: 64, buffer_size: 1000000, gamma: 0.95,
      policy_delay: 2, target_noise: 0.2, target_noise_clip: 0.5, hidden: 128, max_steps: 200,
      train_freq: 50, train_freq_unit: episode, obs_norm: true, n_step: 3}
curriculum:
  name: her
  her: {strategy: future, k: 4}
train: {episodes: 3000, num_envs: 20, seeds: 5, eval_every: 100, eval_goals: 20, checkpoint_every: 0}

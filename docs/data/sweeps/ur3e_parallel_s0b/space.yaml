# Seeds 0-4 of configs/sweeps/ur3e_parallel.yaml's trials 4, 7 and 8 (the first pass at these seeds ran
# C51 on the support [-20, 0], where every target of the task's [0, 1] returns clips to 0, and had no
# combined trials)
- {td3.num_atoms: 51, td3.v_min: 0.0, td3.v_max: 1.0}
- {td3.obs_norm: true, td3.n_step: 3}
- {td3.obs_norm: true, td3.n_step: 3, td3.critic_layernorm: true}

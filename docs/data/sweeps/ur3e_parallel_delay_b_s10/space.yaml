# configs/sweeps/ur3e_parallel_delay.yaml's trial 2 alone (policy delay 1 on top of the winner), run after
# trials 0 and 1, at the same three seed bases
- {td3.policy_delay: 1, td3.obs_norm: true, td3.n_step: 3}

# The registry of reported experiments (issue 41): `asp-jax report` writes RESULTS.md's generated tables
# from it and docs/data; `asp-jax report --check` fails where they differ, where a required row has no
# experiment, or where a row's data lack its seeds or episode (asp_jax/apps/report.py).
#
# An experiment: figure (the thesis's), label, config, data (directories under docs/data; seed pieces of
# one config combine), episode (compared there), seeds, loop (faithful: the thesis's one PPO update per
# episode and its STOP step, issue 18; vectorised: one update per iteration and the other three
# pre-issue-18 choices; "per iteration": faithful but for Alice's update per iteration; "–": no Alice),
# thesis (reading, section, and value where the thesis's text gives a number: the verdict is then computed
# from the CI), verdict (where there is no number; it may only describe the row, a comparison goes in a
# table's compare list), covers (required ids it answers besides its own), column (a metrics.csv column
# other than eval_success), last (each seed's mean over its last N evaluations up to the episode).
# A table: title, rows, compare (pairs, Holm-corrected over the table), thesis: false (rows beyond the
# thesis: no thesis, reading or verdict columns), file (another file than RESULTS.md), brief (the README's).

required: [fig6.2, fig6.4, fig6.7, fig6.9, fig7.1, fig7.4, fig7.6, fig7.8]
dropped: {}

tables:
  summary:
    title: "Evaluation success on the 20 evaluation goals (thesis §7.1; the point mass: its own evaluation), 5 seeds per row"
    rows: [fig6.4_default, fig6.4_two_alices, fig6.7_random_init, fig6.7_random_goals, fig6.9_asp, fig6.9_bc,
           fig7.1_dense_random, fig7.1_dense_asp, fig7.1_dense_asp_bc, fig7.4_random, fig7.4_asp, fig7.4_asp_bc,
           fig7.6_window, fig7.6_window_randgoal, fig7.8_her, ur3e_her_stored]
    compare:
      - [fig6.4_two_alices, fig6.9_asp]
      - [fig6.7_random_init, fig6.7_random_goals]
      - [fig6.7_random_init, fig6.4_default]
      - [fig6.9_bc, fig6.9_asp]
      - [fig7.1_dense_asp, fig7.1_dense_random]
      - [fig7.1_dense_asp_bc, fig7.1_dense_asp]
      - [fig7.4_asp, fig7.4_random]
      - [fig7.4_asp_bc, fig7.4_asp]
      - [fig7.6_window, fig7.4_asp]
      - [fig7.6_window_randgoal, fig7.6_window]
      - [fig7.8_her, fig7.4_asp_bc]

  readme:
    file: README.md
    brief: true
    rows: [fig7.8_her, fig7.4_asp, fig7.4_asp_bc, fig7.6_window, fig7.4_random, fig7.1_dense_random,
           fig6.7_random_init, fig6.7_random_goals]

  pm_teachers:
    file: docs/TEACHERS.md
    title: "2-D point mass from the fixed start, the updated Bob for every row (issue 20): goal teachers, 5 seeds, 4,000 episodes"
    thesis: false
    rows: [fig6.9_asp, pm_random, pm_her, pm_vds, pm_mega]
    compare:
      - [pm_vds, fig6.9_asp]
      - [pm_mega, fig6.9_asp]
      - [pm_vds, pm_random]
      - [pm_mega, pm_random]
      - [pm_her, pm_random]

  pm_proposals:
    file: docs/TEACHERS.md
    title: "2-D point mass from the fixed start, the updated Bob (issue 20): the thesis's proposals on ASP, 5 seeds, 4,000 episodes"
    thesis: false
    rows: [fig6.9_asp, pm_per, pm_stop_head, pm_demo, fig6.9_bc, fig6.4_two_alices, pm_svpg]
    compare:
      - [pm_per, fig6.9_asp]
      - [pm_stop_head, fig6.9_asp]
      - [pm_demo, fig6.9_asp]
      - [pm_svpg, fig6.4_two_alices]

  dense:
    title: "UR3e dense (Fig. 7.1): early learning and the last 5 evaluations, 5 seeds"
    rows: [dense_random_1000, dense_asp_1000, dense_random_last5, dense_asp_last5, dense_asp_bc_last5]
    compare:
      - [dense_asp_1000, dense_random_1000]
      - [dense_asp_last5, dense_random_last5]
      - [dense_asp_bc_last5, dense_asp_last5]
      - [dense_asp_bc_last5, dense_random_last5]

  ur3e_lengths:
    title: "UR3e sparse: the faithful and the vectorised loop at 4,000 episodes, HER's two terminal rules and training success, and the runs that went on"
    rows: [fig7.4_asp, ur3e_asp_vec, ur3e_asp_vec_10000, fig7.4_asp_bc, ur3e_asp_bc_10000, ur3e_asp_bc_vec,
           ur3e_asp_bc_vec_5800, fig7.8_her, ur3e_her_train, ur3e_her_10000, ur3e_her_stored, ur3e_her_stored_train]
    compare:
      - [ur3e_asp_vec, fig7.4_asp]
      - [ur3e_asp_bc_vec, fig7.4_asp_bc]
      - [ur3e_her_stored, fig7.8_her]
      - [ur3e_her_stored_train, ur3e_her_train]

  ur3e_early:
    title: "UR3e sparse: ASP + BC against ASP at 2,000 episodes (the thesis: BC \"slightly increases the initial learning speed\"), 5 seeds"
    rows: [ur3e_asp_2000, ur3e_asp_bc_2000, ur3e_asp_vec_2000, ur3e_asp_bc_vec_2000]
    compare:
      - [ur3e_asp_bc_2000, ur3e_asp_2000]
      - [ur3e_asp_bc_vec_2000, ur3e_asp_vec_2000]

  ur3e_one_factor:
    title: "UR3e sparse, plain ASP (Table B.5): the faithful loop with one of its four choices switched back, 5 seeds, 4,000 episodes"
    thesis: false
    rows: [fig7.4_asp, ur3e_sepnets, ur3e_iteration, ur3e_gaussnoise, ur3e_stoprecorded, ur3e_asp_vec]
    compare:
      - [ur3e_sepnets, fig7.4_asp]
      - [ur3e_iteration, fig7.4_asp]
      - [ur3e_gaussnoise, fig7.4_asp]
      - [ur3e_stoprecorded, fig7.4_asp]

  ur3e_teachers:
    file: docs/TEACHERS.md
    title: "UR3e sparse, Table B.5's Bob for every row but the last (Table 7.2's HER) (issue 20): goal teachers, 5 seeds, 4,000 episodes"
    thesis: false
    rows: [fig7.4_asp, ur3e_random_b5, ur3e_vds, ur3e_mega, ur3e_mega_target, ur3e_her_b5, ur3e_mega_her, fig7.8_her]
    compare:
      - [ur3e_random_b5, fig7.4_asp]
      - [ur3e_vds, ur3e_random_b5]
      - [ur3e_mega, ur3e_random_b5]
      - [ur3e_her_b5, ur3e_random_b5]
      - [ur3e_mega_her, ur3e_her_b5]
      - [fig7.8_her, ur3e_her_b5]

  ur3e_proposals:
    file: docs/TEACHERS.md
    title: "UR3e sparse, Table B.5's Bob (issue 20): the thesis's proposals and several Alices, 5 seeds, 4,000 episodes"
    thesis: false
    rows: [fig7.4_asp, ur3e_stophead, ur3e_per, ur3e_demo, ur3e_iteration, ur3e_svpg, ur3e_four_alices]
    compare:
      - [ur3e_stophead, fig7.4_asp]
      - [ur3e_per, fig7.4_asp]
      - [ur3e_demo, fig7.4_asp]
      - [ur3e_svpg, ur3e_iteration]
      - [ur3e_four_alices, ur3e_iteration]

  her_fast:
    title: "UR3e sparse HER: the fast recipe (issue 17, Bob [128, 128], γ 0.95) against Table 7.2's config, 5 seeds"
    thesis: false
    rows: [her_fast_1000, ur3e_her_1000, her_fast_3000, ur3e_her_3000]
    compare:
      - [her_fast_1000, ur3e_her_1000]
      - [her_fast_3000, ur3e_her_3000]

  bob_options:
    file: bench/README.md
    title: "Bob's learner options of issue 42 (item 4: obs_norm + n_step 3, the parallel config's winner) on the sparse UR3e curricula, without and with them, 5 seeds, evaluation success"
    thesis: false
    rows: [asp_4000, asp_opts_4000, window_4000, window_opts_4000, vds_4000, vds_opts_4000, mega_4000, mega_opts_4000]
    compare:
      - [asp_opts_4000, asp_4000]
      - [window_opts_4000, window_4000]
      - [vds_opts_4000, vds_4000]
      - [mega_opts_4000, mega_4000]

  bob_options_dense:
    file: bench/README.md
    title: "Bob's learner options of issue 42 (obs_norm + n_step 3) on the dense UR3e configs (Fig. 7.1's task), ASP and random goals, without and with them, 5 seeds, evaluation success"
    thesis: false
    rows: [dense_asp_100_short, dense_asp_opts_100_short, dense_asp_300_short, dense_asp_opts_300_short,
           dense_asp_4000, dense_asp_opts_4000, dense_random_opts_4000]
    compare:
      - [dense_asp_opts_100_short, dense_asp_100_short]
      - [dense_asp_opts_300_short, dense_asp_300_short]
      - [dense_asp_opts_4000, dense_asp_4000]

  maze_hard:
    file: docs/HARD_SUBSPACES.md
    title: "The U-maze (issue 40 (c), docs/preregistration/maze.md): success on the 10 hard evaluation goals at episode 2,000, one Bob, 5 seeds"
    thesis: false
    alternative: greater
    rows: [maze_her, maze_her_focus, maze_random, maze_asp_her, maze_asp_4alices_her, maze_asp_bc_her, maze_vds_her, maze_mega_her, maze_asp_past_her, maze_asp_reset_her, maze_asp_curious_her]
    compare:
      - [maze_her_focus, maze_her]
      - [maze_random, maze_her]
      - [maze_asp_her, maze_her]
      - [maze_asp_4alices_her, maze_her]
      - [maze_asp_bc_her, maze_her]
      - [maze_vds_her, maze_her]
      - [maze_mega_her, maze_her]
      - [maze_asp_past_her, maze_her]
      - [maze_asp_reset_her, maze_her]
      - [maze_asp_curious_her, maze_her]

  maze_hard_below:
    file: docs/HARD_SUBSPACES.md
    title: "The U-maze, hard goals: the pre-registration's mirrored tests (H1: the row below HER), the rows above"
    thesis: false
    only_compare: true
    alternative: less
    rows: [maze_her, maze_her_focus, maze_random, maze_asp_her, maze_asp_4alices_her, maze_asp_bc_her, maze_vds_her, maze_mega_her, maze_asp_past_her, maze_asp_reset_her, maze_asp_curious_her]
    compare:
      - [maze_her_focus, maze_her]
      - [maze_random, maze_her]
      - [maze_asp_her, maze_her]
      - [maze_asp_4alices_her, maze_her]
      - [maze_asp_bc_her, maze_her]
      - [maze_vds_her, maze_her]
      - [maze_mega_her, maze_her]
      - [maze_asp_past_her, maze_her]
      - [maze_asp_reset_her, maze_her]
      - [maze_asp_curious_her, maze_her]

  maze_easy:
    file: docs/HARD_SUBSPACES.md
    title: "The U-maze: success on the 40 other evaluation goals at episode 2,000 (the pre-registration's guard: at most 0.05 below HER)"
    thesis: false
    column: eval_success_easy
    rows: [maze_her, maze_her_focus, maze_random, maze_asp_her, maze_asp_4alices_her, maze_asp_bc_her, maze_vds_her, maze_mega_her, maze_asp_past_her, maze_asp_reset_her, maze_asp_curious_her]

  near_base_hard:
    file: docs/HARD_SUBSPACES.md
    title: "The UR3e near the base (issue 40 (b), docs/preregistration/near_base.md): success on the 10 evaluation goals within 0.3 m of the base at episode 2,000, one Bob, 5 seeds"
    thesis: false
    alternative: greater
    rows: [near_base_her, near_base_her_focus, near_base_random, near_base_asp_her, near_base_asp_4alices_her, near_base_asp_bc_her, near_base_vds_her, near_base_mega_her, near_base_asp_past_her, near_base_asp_reset_her, near_base_asp_curious_her]
    compare:
      - [near_base_her_focus, near_base_her]
      - [near_base_random, near_base_her]
      - [near_base_asp_her, near_base_her]
      - [near_base_asp_4alices_her, near_base_her]
      - [near_base_asp_bc_her, near_base_her]
      - [near_base_vds_her, near_base_her]
      - [near_base_mega_her, near_base_her]
      - [near_base_asp_past_her, near_base_her]
      - [near_base_asp_reset_her, near_base_her]
      - [near_base_asp_curious_her, near_base_her]

  near_base_hard_below:
    file: docs/HARD_SUBSPACES.md
    title: "The UR3e near the base, hard goals: the mirrored tests (H1: the row below HER), the rows above"
    thesis: false
    only_compare: true
    alternative: less
    rows: [near_base_her, near_base_her_focus, near_base_random, near_base_asp_her, near_base_asp_4alices_her, near_base_asp_bc_her, near_base_vds_her, near_base_mega_her, near_base_asp_past_her, near_base_asp_reset_her, near_base_asp_curious_her]
    compare:
      - [near_base_her_focus, near_base_her]
      - [near_base_random, near_base_her]
      - [near_base_asp_her, near_base_her]
      - [near_base_asp_4alices_her, near_base_her]
      - [near_base_asp_bc_her, near_base_her]
      - [near_base_vds_her, near_base_her]
      - [near_base_mega_her, near_base_her]
      - [near_base_asp_past_her, near_base_her]
      - [near_base_asp_reset_her, near_base_her]
      - [near_base_asp_curious_her, near_base_her]

  near_base_easy:
    file: docs/HARD_SUBSPACES.md
    title: "The UR3e near the base: success on the 40 other evaluation goals at episode 2,000 (the guard: at most 0.05 below HER)"
    thesis: false
    column: eval_success_easy
    rows: [near_base_her, near_base_her_focus, near_base_random, near_base_asp_her, near_base_asp_4alices_her, near_base_asp_bc_her, near_base_vds_her, near_base_mega_her, near_base_asp_past_her, near_base_asp_reset_her, near_base_asp_curious_her]

  fig6_2:
    title: "1-D point mass from the origin, Alice's reward structures (Fig. 6.2, §6.5.1): evaluation success at episode 400, 5 seeds"
    rows: [fig6.2_time, fig6.2_sparse, fig6.2_sparse_window]
    compare:
      - [fig6.2_time, fig6.2_sparse]
      - [fig6.2_time, fig6.2_sparse_window]
      - [fig6.2_sparse_window, fig6.2_sparse]

  box_hard:
    file: docs/HARD_SUBSPACES.md
    title: "The UR3e and an open box (issue 40 (a), docs/preregistration/box.md): success on the 10 evaluation goals inside the box at episode 2,000, one Bob, 5 seeds"
    thesis: false
    alternative: greater
    rows: [box_her, box_her_focus]
    compare:
      - [box_her_focus, box_her]

  box_hard_below:
    file: docs/HARD_SUBSPACES.md
    title: "The box, inside: the mirrored test (H1: the row below HER)"
    thesis: false
    only_compare: true
    alternative: less
    rows: [box_her, box_her_focus]
    compare:
      - [box_her_focus, box_her]

  box_easy:
    file: docs/HARD_SUBSPACES.md
    title: "The box: success on the 40 goals outside it at episode 2,000 (the guard: at most 0.05 below HER)"
    thesis: false
    column: eval_success_easy
    rows: [box_her, box_her_focus]

experiments:
  fig6.4_default:
    figure: "Fig. 6.4"
    label: "2-D point mass, ASP from a fixed initial state (default)"
    config: configs/pointmass_2d_fixed_default.yaml
    data: [docs/data/pointmass_2d_fixed_default_seeds01, docs/data/pointmass_2d_fixed_default_seeds234]
    episode: 4000
    seeds: 5
    loop: faithful
    covers: [fig6.4]
    thesis: {reading: "Bob's performance is very low", section: "§6.5.2"}
    verdict: "low, as the thesis says"
  fig6.4_two_alices:
    figure: "Fig. 6.4"
    label: "2-D point mass, two Alices taking turns (updated Bob)"
    config: "configs/pointmass_2d_two_alices.yaml + curriculum.asp.alice_updates=iteration"
    data: [docs/data/pointmass_2d_two_alices_iteration]
    episode: 4000
    seeds: 5
    loop: per iteration
    thesis: {reading: "did not increase performance", section: "§6.5.2"}
    verdict: "low, as the thesis says"
  fig6.7_random_init:
    figure: "Fig. 6.7"
    label: "2-D point mass, ASP from random initial states"
    config: configs/pointmass_2d_random_init.yaml
    data: [docs/data/pointmass_2d_random_init]
    episode: 4000
    seeds: 5
    loop: faithful
    covers: [fig6.7]
    thesis: {reading: "enables Bob to learn the task", section: "§6.5.2"}
    verdict: "learns the task, as the thesis says"
  fig6.7_random_goals:
    figure: "Fig. 6.7"
    label: "2-D point mass, random goals"
    config: configs/pointmass_2d_random_goals.yaml
    data: [docs/data/pointmass_2d_random_goals]
    episode: 4000
    seeds: 5
    thesis: {reading: "does not result in a good performance", section: "§6.5.2"}
    verdict: "learns the task: the thesis's reading is not seen"
  fig6.9_asp:
    figure: "Fig. 6.9"
    label: "2-D point mass, ASP (updated hyperparameters)"
    config: configs/pointmass_2d_fixed_updated.yaml
    data: [docs/data/pointmass_2d_updated_asp]
    episode: 4000
    seeds: 5
    loop: faithful
    thesis: {reading: "low (the baseline for BC)", section: "§6.5.3"}
    verdict: "low, as the thesis says"
  fig6.9_bc:
    figure: "Fig. 6.9"
    label: "2-D point mass, ASP + BC (updated hyperparameters)"
    config: configs/pointmass_2d_fixed_bc.yaml
    data: [docs/data/pointmass_2d_updated_asp_bc]
    episode: 4000
    seeds: 5
    loop: faithful
    covers: [fig6.9]
    thesis: {reading: "BC increases Bob's performance, with a significantly increased std", section: "§6.5.3"}
    verdict: "see its comparison with ASP"
  fig7.1_dense_random:
    figure: "Fig. 7.1, Table B.1"
    label: "UR3e dense, random goals"
    config: configs/ur3e_dense_random.yaml
    data: [docs/data/ur3e_dense_random_4000ep_seeds01, docs/data/ur3e_dense_random_4000ep_seeds234]
    episode: 4000
    seeds: 5
    covers: [fig7.1]
    thesis: {reading: "manages to reach almost all goals", section: "§7.2.1"}
    verdict: "reaches almost all goals, as the thesis says"
  fig7.1_dense_asp:
    figure: "Fig. 7.1, Table B.2"
    label: "UR3e dense, ASP"
    config: configs/ur3e_dense_asp.yaml
    data: [docs/data/ur3e_dense_asp_4000ep_seeds01, docs/data/ur3e_dense_asp_4000ep_seeds234]
    episode: 4000
    seeds: 5
    loop: faithful
    thesis: {reading: "lower than random goals", section: "§7.2.2"}
    verdict: "see its comparison with random goals"
  fig7.1_dense_asp_bc:
    figure: "Fig. 7.1, Table B.3"
    label: "UR3e dense, ASP + BC"
    config: configs/ur3e_dense_asp_bc.yaml
    data: [docs/data/ur3e_dense_asp_bc_4000ep_seeds01, docs/data/ur3e_dense_asp_bc_4000ep_seeds234]
    episode: 4000
    seeds: 5
    loop: faithful
    thesis: {reading: "BC increases it slightly, with less variance", section: "§7.2.2"}
    verdict: "see its comparison with ASP"
  fig7.4_random:
    figure: "Fig. 7.4, Table B.4"
    label: "UR3e sparse, random goals"
    config: configs/ur3e_sparse_random.yaml
    data: [docs/data/ur3e_sparse_random_4000ep_seeds01, docs/data/ur3e_sparse_random_4000ep_seed2,
           docs/data/ur3e_sparse_random_4000ep_seed3, docs/data/ur3e_sparse_random_4000ep_seed4]
    episode: 4000
    seeds: 5
    covers: [fig7.4]
    thesis: {reading: "not able to learn anything (~0)", section: "§7.3.1", value: 0.0}
  fig7.4_asp:
    figure: "Fig. 7.4"
    label: "UR3e sparse, ASP"
    config: configs/ur3e_sparse_asp.yaml
    data: [docs/data/ur3e_sparse_asp_faithful_4000ep]
    episode: 4000
    seeds: 5
    loop: faithful
    thesis: {reading: "improves on random goals, plateaus around 0.2", section: "§7.3.2; the number: the extended abstract", value: 0.2}
  fig7.4_asp_bc:
    figure: "Fig. 7.4"
    label: "UR3e sparse, ASP + BC"
    config: configs/ur3e_sparse_asp_bc.yaml
    data: [docs/data/ur3e_sparse_asp_bc_faithful_4000ep]
    episode: 4000
    seeds: 5
    loop: faithful
    thesis: {reading: "does not improve that asymptotic performance (~0.2)", section: "§7.3.2; the extended abstract", value: 0.2}
  fig7.6_window:
    figure: "Fig. 7.6"
    label: "UR3e sparse, ASP + dynamic windowing"
    config: configs/ur3e_sparse_asp_window.yaml
    data: [docs/data/ur3e_sparse_asp_window_faithful_4000ep]
    episode: 4000
    seeds: 5
    loop: faithful
    covers: [fig7.6]
    thesis: {reading: "increases it to about 0.4, then stagnates", section: "§7.3.2; the number: the extended abstract", value: 0.4}
  fig7.6_window_randgoal:
    figure: "Fig. 7.6, Table B.8"
    label: "UR3e sparse, windowing + a random goal every 4th episode"
    config: configs/ur3e_sparse_asp_window_randgoal.yaml
    data: [docs/data/ur3e_sparse_asp_window_randgoal_faithful_4000ep_seeds012,
           docs/data/ur3e_sparse_asp_window_randgoal_faithful_4000ep_seeds34]
    episode: 4000
    seeds: 5
    loop: faithful
    thesis: {reading: "no gain over windowing alone", section: "§7.3.2"}
    verdict: "see its comparison with windowing (a different Bob: Table B.8's)"
  fig7.8_her:
    figure: "Fig. 7.8, Table 7.2"
    label: "UR3e sparse, HER"
    config: "ur3e_sparse_her + curriculum.her.terminal=success"
    data: [docs/data/ur3e_sparse_her]
    episode: 4000
    seeds: 5
    covers: [fig7.8]
    thesis: {reading: "stagnates around 0.8 (on its training episodes)", section: "§7.3.3", value: 0.8}

  # -- beyond the thesis on the 2-D point mass (issue 20): configs/pointmass_2d_fixed_updated.yaml + one --set
  pm_random: {figure: "–", label: "PM: random goals", config: "pointmass_2d_fixed_updated + curriculum.name=random",
              data: [docs/data/pointmass_2d_updated_random], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  pm_her: {figure: "–", label: "PM: HER", config: "pointmass_2d_fixed_updated + curriculum.name=her",
           data: [docs/data/pointmass_2d_updated_her], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  pm_vds: {figure: "–", label: "PM: VDS", config: "pointmass_2d_fixed_updated + curriculum.name=vds",
           data: [docs/data/pointmass_2d_updated_vds], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  pm_mega: {figure: "–", label: "PM: MEGA (minimum density)", config: "pointmass_2d_fixed_updated + curriculum.name=mega",
            data: [docs/data/pointmass_2d_updated_mega], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  pm_per: {figure: "–", label: "PM: ASP + PER with recency", config: "pointmass_2d_fixed_updated + td3.per_*",
           data: [docs/data/pointmass_2d_updated_asp_per], episode: 4000, seeds: 5, loop: faithful,
           verdict: "a proposal of the thesis (§7.4), not run there"}
  pm_stop_head: {figure: "–", label: "PM: ASP + STOP head", config: "pointmass_2d_fixed_updated + curriculum.asp.stop=head",
                 data: [docs/data/pointmass_2d_updated_asp_stop_head], episode: 4000, seeds: 5, loop: faithful,
                 verdict: "a proposal of the thesis, not run there"}
  pm_demo: {figure: "–", label: "PM: ASP + demonstration buffer, Q-filter",
            config: "pointmass_2d_fixed_updated + curriculum.asp.demo_buffer, td3.bc_coef=1, td3.q_filter",
            data: [docs/data/pointmass_2d_updated_asp_demo], episode: 4000, seeds: 5, loop: faithful,
            verdict: "a proposal of the thesis, not run there"}
  pm_svpg: {figure: "–", label: "PM: two Alices kept apart by SVPG", config: configs/pointmass_2d_svpg.yaml,
            data: [docs/data/pointmass_2d_svpg], episode: 4000, seeds: 5, loop: per iteration,
            verdict: "a proposal of the thesis, not run there"}

  # -- UR3e dense (Fig. 7.1): early learning and the last 5 evaluations
  dense_random_1000: {figure: "Fig. 7.1, Table B.1", label: "dense, random goals, at 1,000", config: configs/ur3e_dense_random.yaml,
                      data: [docs/data/ur3e_dense_random_4000ep_seeds01, docs/data/ur3e_dense_random_4000ep_seeds234],
                      episode: 1000, seeds: 5, thesis: {reading: "learns faster at first than ASP", section: "§7.2.2"},
                      verdict: "see its comparison with ASP"}
  dense_asp_1000: {figure: "Fig. 7.1, Table B.2", label: "dense, ASP, at 1,000", config: configs/ur3e_dense_asp.yaml,
                   data: [docs/data/ur3e_dense_asp_4000ep_seeds01, docs/data/ur3e_dense_asp_4000ep_seeds234],
                   episode: 1000, seeds: 5, loop: faithful,
                   thesis: {reading: "slower initial learning than random goals", section: "§7.2.2"},
                   verdict: "see its comparison with random goals"}
  dense_random_last5: {figure: "Fig. 7.1, Table B.1", label: "dense, random goals, last 5", config: configs/ur3e_dense_random.yaml,
                       data: [docs/data/ur3e_dense_random_4000ep_seeds01, docs/data/ur3e_dense_random_4000ep_seeds234],
                       episode: 4000, last: 5, seeds: 5, thesis: {reading: "reaches almost all goals", section: "§7.2.1"},
                       verdict: "reaches almost all goals, as the thesis says"}
  dense_asp_last5: {figure: "Fig. 7.1, Table B.2", label: "dense, ASP, last 5", config: configs/ur3e_dense_asp.yaml,
                    data: [docs/data/ur3e_dense_asp_4000ep_seeds01, docs/data/ur3e_dense_asp_4000ep_seeds234],
                    episode: 4000, last: 5, seeds: 5, loop: faithful,
                    thesis: {reading: "lower than random goals", section: "§7.2.2"}, verdict: "see its comparison with random goals"}
  dense_asp_bc_last5: {figure: "Fig. 7.1, Table B.3", label: "dense, ASP + BC, last 5", config: configs/ur3e_dense_asp_bc.yaml,
                       data: [docs/data/ur3e_dense_asp_bc_4000ep_seeds01, docs/data/ur3e_dense_asp_bc_4000ep_seeds234],
                       episode: 4000, last: 5, seeds: 5, loop: faithful,
                       thesis: {reading: "slightly above ASP, still below random goals", section: "§7.2.2"},
                       verdict: "see its comparisons"}

  # -- UR3e sparse: the vectorised loop (the configs before issue 18), HER's own metric, longer runs
  ur3e_asp_vec: {figure: "Fig. 7.4", label: "UR3e sparse, ASP, vectorised loop",
                 config: "configs/ur3e_sparse_asp.yaml before issue 18", data: [docs/data/ur3e_sparse_asp], episode: 4000,
                 seeds: 5, loop: vectorised,
                 thesis: {reading: "plateaus around 0.2", section: "§7.3.2; the extended abstract", value: 0.2}}
  ur3e_asp_vec_10000: {figure: "Fig. 7.4", label: "UR3e sparse, ASP, vectorised loop, 10,000 episodes",
                       config: "configs/ur3e_sparse_asp.yaml before issue 18", data: [docs/data/ur3e_sparse_asp],
                       episode: 10000, seeds: 5, loop: vectorised, thesis: {reading: "plateaus around 0.2"},
                       verdict: "past the thesis's likely length (4,000): not compared"}
  ur3e_asp_bc_10000: {figure: "Fig. 7.4, Table B.6", label: "UR3e sparse, ASP + BC, continued to 10,000 episodes",
                      config: configs/ur3e_sparse_asp_bc.yaml, data: [docs/data/ur3e_sparse_asp_bc_faithful_10000ep],
                      episode: 10000, seeds: 5, loop: faithful, thesis: {reading: "~0.2"},
                      verdict: "past the thesis's likely length (4,000): not compared"}
  ur3e_asp_bc_vec: {figure: "Fig. 7.4, Table B.6", label: "UR3e sparse, ASP + BC, vectorised loop",
                    config: "configs/ur3e_sparse_asp_bc.yaml before issue 18", data: [docs/data/ur3e_sparse_asp_bc],
                    episode: 4000, seeds: 5, loop: vectorised,
                    thesis: {reading: "does not improve that asymptotic performance (~0.2)", section: "§7.3.2", value: 0.2}}
  ur3e_asp_bc_vec_5800: {figure: "Fig. 7.4, Table B.6", label: "UR3e sparse, ASP + BC, vectorised loop, 5,800 episodes (shortened)",
                         config: "configs/ur3e_sparse_asp_bc.yaml before issue 18", data: [docs/data/ur3e_sparse_asp_bc],
                         episode: 5800, seeds: 5, loop: vectorised, thesis: {reading: "~0.2"},
                         verdict: "past the thesis's likely length (4,000): not compared"}
  ur3e_her_train: {figure: "Fig. 7.8, Table 7.2", label: "UR3e sparse, HER, training success", config: "ur3e_sparse_her + curriculum.her.terminal=success",
                   data: [docs/data/ur3e_sparse_her], episode: 4000, seeds: 5, column: train_success,
                   thesis: {reading: "stagnates around 0.8 (on its training episodes)", section: "§7.3.3", value: 0.8}}
  ur3e_her_10000: {figure: "Fig. 7.8, Table 7.2", label: "UR3e sparse, HER, 10,000 episodes", config: "ur3e_sparse_her + curriculum.her.terminal=success",
                   data: [docs/data/ur3e_sparse_her], episode: 10000, seeds: 5, thesis: {reading: "stagnates around 0.8"},
                   verdict: "past the thesis's likely length (4,000): not compared"}
  # -- issue 41: the HER config as it is (her.terminal: stored, as SB3's HerReplayBuffer), run in two seed pieces
  ur3e_her_stored: {figure: "Fig. 7.8, Table 7.2", label: "UR3e sparse, HER, stored termination (the config as it is)",
                    config: configs/ur3e_sparse_her.yaml,
                    data: [docs/data/ur3e_sparse_her_4000ep_seeds01, docs/data/ur3e_sparse_her_4000ep_seeds234],
                    episode: 4000, seeds: 5,
                    thesis: {reading: "stagnates around 0.8 (on its training episodes)", section: "§7.3.3", value: 0.8}}
  ur3e_her_stored_train: {figure: "Fig. 7.8, Table 7.2", label: "UR3e sparse, HER, stored termination, training success",
                          config: configs/ur3e_sparse_her.yaml,
                          data: [docs/data/ur3e_sparse_her_4000ep_seeds01, docs/data/ur3e_sparse_her_4000ep_seeds234],
                          episode: 4000, seeds: 5, column: train_success,
                          thesis: {reading: "stagnates around 0.8 (on its training episodes)", section: "§7.3.3", value: 0.8}}

  # -- UR3e sparse at 2,000 episodes: BC's initial learning speed
  ur3e_asp_2000: {figure: "Fig. 7.4", label: "ASP at 2,000, faithful", config: configs/ur3e_sparse_asp.yaml,
                  data: [docs/data/ur3e_sparse_asp_faithful_4000ep], episode: 2000, seeds: 5, loop: faithful,
                  thesis: {reading: "the baseline for BC", section: "§7.3.2"}, verdict: "see its comparison with ASP + BC"}
  ur3e_asp_bc_2000: {figure: "Fig. 7.4", label: "ASP + BC at 2,000, faithful", config: configs/ur3e_sparse_asp_bc.yaml,
                     data: [docs/data/ur3e_sparse_asp_bc_faithful_4000ep], episode: 2000, seeds: 5, loop: faithful,
                     thesis: {reading: "slightly increases the initial learning speed", section: "§7.3.2"},
                     verdict: "see its comparison with ASP"}
  ur3e_asp_vec_2000: {figure: "Fig. 7.4", label: "ASP at 2,000, vectorised", config: "configs/ur3e_sparse_asp.yaml before issue 18",
                      data: [docs/data/ur3e_sparse_asp], episode: 2000, seeds: 5, loop: vectorised,
                      thesis: {reading: "the baseline for BC", section: "§7.3.2"}, verdict: "see its comparison with ASP + BC"}
  ur3e_asp_bc_vec_2000: {figure: "Fig. 7.4", label: "ASP + BC at 2,000, vectorised",
                         config: "configs/ur3e_sparse_asp_bc.yaml before issue 18", data: [docs/data/ur3e_sparse_asp_bc],
                         episode: 2000, seeds: 5, loop: vectorised,
                         thesis: {reading: "slightly increases the initial learning speed", section: "§7.3.2"},
                         verdict: "see its comparison with ASP"}

  # -- UR3e sparse, plain ASP: one factor of the faithful loop at a time (issue 18)
  ur3e_sepnets: {figure: "–", label: "ASP, ppo.shared_trunk=false", config: "configs/ur3e_sparse_asp.yaml + ppo.shared_trunk=false",
                 data: [docs/data/ur3e_sparse_asp_faithful_sepnets_4000ep], episode: 4000, seeds: 5, loop: "faithful, one switch",
                 verdict: "an ablation"}
  ur3e_iteration: {figure: "–", label: "ASP, curriculum.asp.alice_updates=iteration",
                   config: "configs/ur3e_sparse_asp.yaml + curriculum.asp.alice_updates=iteration",
                   data: [docs/data/ur3e_sparse_asp_iteration_4000ep], episode: 4000, seeds: 5, loop: per iteration,
                   verdict: "an ablation"}
  ur3e_gaussnoise: {figure: "–", label: "ASP, td3.uniform_target_noise=false",
                    config: "configs/ur3e_sparse_asp.yaml + td3.uniform_target_noise=false",
                    data: [docs/data/ur3e_sparse_asp_faithful_gaussnoise_4000ep], episode: 4000, seeds: 5,
                    loop: "faithful, one switch", verdict: "an ablation"}
  ur3e_stoprecorded: {figure: "–", label: "ASP, curriculum.asp.stop_step=recorded",
                      config: "configs/ur3e_sparse_asp.yaml + curriculum.asp.stop_step=recorded",
                      data: [docs/data/ur3e_sparse_asp_faithful_stoprecorded_4000ep], episode: 4000, seeds: 5,
                      loop: "faithful, one switch", verdict: "an ablation"}

  # -- beyond the thesis on the UR3e (issue 20): configs/ur3e_sparse_asp.yaml (Table B.5's Bob) + one --set
  ur3e_random_b5: {figure: "–", label: "UR3e: random goals, B.5's Bob", config: "ur3e_sparse_asp + curriculum.name=random",
                   data: [docs/data/ur3e_sparse_random_4000ep], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  ur3e_vds: {figure: "–", label: "UR3e: VDS", config: "ur3e_sparse_asp + curriculum.name=vds",
             data: [docs/data/ur3e_sparse_vds_4000ep], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  ur3e_mega: {figure: "–", label: "UR3e: MEGA", config: "ur3e_sparse_asp + curriculum.name=mega",
              data: [docs/data/ur3e_sparse_mega_4000ep], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  ur3e_mega_target: {figure: "–", label: "UR3e: MEGA, target space only",
                     config: "ur3e_sparse_asp + curriculum.name=mega, mega_target_only=true",
                     data: [docs/data/ur3e_sparse_mega_target_4000ep], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  ur3e_her_b5: {figure: "–", label: "UR3e: HER, B.5's Bob", config: "ur3e_sparse_asp + curriculum.name=her, her_terminal=stored",
                data: [docs/data/ur3e_sparse_her_b5bob_4000ep], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  ur3e_mega_her: {figure: "–", label: "UR3e: MEGA + HER relabelling",
                  config: "ur3e_sparse_asp + curriculum.name=mega, hindsight=true, her_terminal=stored",
                  data: [docs/data/ur3e_sparse_mega_her_4000ep_seeds012, docs/data/ur3e_sparse_mega_her_4000ep_seeds34],
                  episode: 4000, seeds: 5, verdict: "not in the thesis"}
  ur3e_stophead: {figure: "–", label: "UR3e: ASP + STOP head", config: "ur3e_sparse_asp + curriculum.asp.stop=head",
                  data: [docs/data/ur3e_sparse_asp_stophead_faithful_4000ep_seeds012,
                         docs/data/ur3e_sparse_asp_stophead_faithful_4000ep_seeds34],
                  episode: 4000, seeds: 5, loop: faithful, verdict: "a proposal of the thesis, not run there"}
  ur3e_per: {figure: "–", label: "UR3e: ASP + PER with recency", config: configs/ur3e_sparse_asp_per.yaml,
             data: [docs/data/ur3e_sparse_asp_per_faithful_4000ep_seeds012, docs/data/ur3e_sparse_asp_per_faithful_4000ep_seeds34],
             episode: 4000, seeds: 5, loop: faithful, verdict: "a proposal of the thesis, not run there"}
  ur3e_demo: {figure: "–", label: "UR3e: ASP + demonstration buffer, Q-filter",
              config: "ur3e_sparse_asp + curriculum.asp.demo_buffer, td3.bc_coef=1",
              data: [docs/data/ur3e_sparse_asp_demo_faithful_4000ep], episode: 4000, seeds: 5, loop: faithful,
              verdict: "a proposal of the thesis, not run there"}
  ur3e_svpg: {figure: "–", label: "UR3e: four Alices kept apart by SVPG", config: configs/ur3e_sparse_asp_svpg.yaml,
              data: [docs/data/ur3e_sparse_asp_svpg_4000ep], episode: 4000, seeds: 5, loop: per iteration,
              verdict: "a proposal of the thesis, not run there"}
  ur3e_four_alices: {figure: "–", label: "UR3e: four Alices taking turns",
                     config: "ur3e_sparse_asp + curriculum.asp.alice_updates=iteration, num_alices=4",
                     data: [docs/data/ur3e_sparse_asp_four_alices_iteration_4000ep], episode: 4000, seeds: 5,
                     loop: per iteration, verdict: "the thesis's §6.5 device, not run on the UR3e there"}

  # -- the fast HER recipe (issue 17) against Table 7.2's config
  her_fast_1000: {figure: "–", label: "fast recipe at 1,000", config: configs/ur3e_sparse_her_fast.yaml,
                  data: [docs/data/ur3e_sparse_her_fast], episode: 1000, seeds: 5, verdict: "not in the thesis"}
  ur3e_her_1000: {figure: "Fig. 7.8", label: "Table 7.2's HER at 1,000", config: "ur3e_sparse_her + curriculum.her.terminal=success",
                  data: [docs/data/ur3e_sparse_her], episode: 1000, seeds: 5, verdict: "not in the thesis"}
  her_fast_3000: {figure: "–", label: "fast recipe at 3,000", config: configs/ur3e_sparse_her_fast.yaml,
                  data: [docs/data/ur3e_sparse_her_fast], episode: 3000, seeds: 5, verdict: "not in the thesis"}
  ur3e_her_3000: {figure: "Fig. 7.8", label: "Table 7.2's HER at 3,000", config: "ur3e_sparse_her + curriculum.her.terminal=success",
                  data: [docs/data/ur3e_sparse_her], episode: 3000, seeds: 5, verdict: "not in the thesis"}

  # issue 40 (c): the point-mass U-maze, pre-registered in docs/preregistration/maze.md (one Bob, 5 seeds x 2,000)
  maze_her: {figure: "–", label: "maze: HER", config: "maze_her", data: [docs/data/maze_her_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  maze_her_focus: {figure: "–", label: "maze: HER + failure-weighted goals", config: "maze_her_focus", data: [docs/data/maze_her_focus_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  maze_random: {figure: "–", label: "maze: random goals", config: "maze_random", data: [docs/data/maze_random_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  maze_asp_her: {figure: "–", label: "maze: ASP + HER relabelling", config: "maze_asp_her", data: [docs/data/maze_asp_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  maze_asp_4alices_her: {figure: "–", label: "maze: four Alices + HER relabelling", config: "maze_asp_4alices_her", data: [docs/data/maze_asp_4alices_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  maze_asp_bc_her: {figure: "–", label: "maze: ASP + BC + HER relabelling", config: "maze_asp_bc_her", data: [docs/data/maze_asp_bc_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  maze_vds_her: {figure: "–", label: "maze: VDS + HER relabelling", config: "maze_vds_her", data: [docs/data/maze_vds_her_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  maze_mega_her: {figure: "–", label: "maze: MEGA + HER", config: "maze_mega_her", data: [docs/data/maze_mega_her_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  maze_asp_past_her: {figure: "–", label: "maze: past opponents + HER relabelling", config: "maze_asp_past_her", data: [docs/data/maze_asp_past_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  maze_asp_reset_her: {figure: "–", label: "maze: periodic Alice reset + HER relabelling", config: "maze_asp_reset_her", data: [docs/data/maze_asp_reset_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  maze_asp_curious_her: {figure: "–", label: "maze: curious Alice + HER relabelling", config: "maze_asp_curious_her", data: [docs/data/maze_asp_curious_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}

  # issue 40 (b): the UR3e near the base, pre-registered in docs/preregistration/near_base.md (one Bob, 5 seeds x 2,000)
  near_base_her: {figure: "–", label: "near base: HER", config: "near_base_her", data: [docs/data/near_base_her_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  near_base_her_focus: {figure: "–", label: "near base: HER + failure-weighted goals", config: "near_base_her_focus", data: [docs/data/near_base_her_focus_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  near_base_random: {figure: "–", label: "near base: random goals", config: "near_base_random", data: [docs/data/near_base_random_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  near_base_asp_her: {figure: "–", label: "near base: ASP + HER relabelling", config: "near_base_asp_her", data: [docs/data/near_base_asp_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  near_base_asp_4alices_her: {figure: "–", label: "near base: four Alices + HER relabelling", config: "near_base_asp_4alices_her", data: [docs/data/near_base_asp_4alices_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  near_base_asp_bc_her: {figure: "–", label: "near base: ASP + BC + HER relabelling", config: "near_base_asp_bc_her", data: [docs/data/near_base_asp_bc_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  near_base_vds_her: {figure: "–", label: "near base: VDS + HER relabelling", config: "near_base_vds_her", data: [docs/data/near_base_vds_her_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  near_base_mega_her: {figure: "–", label: "near base: MEGA + HER", config: "near_base_mega_her", data: [docs/data/near_base_mega_her_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  near_base_asp_past_her: {figure: "–", label: "near base: past opponents + HER relabelling", config: "near_base_asp_past_her", data: [docs/data/near_base_asp_past_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  near_base_asp_reset_her: {figure: "–", label: "near base: periodic Alice reset + HER relabelling", config: "near_base_asp_reset_her", data: [docs/data/near_base_asp_reset_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}
  near_base_asp_curious_her: {figure: "–", label: "near base: curious Alice + HER relabelling", config: "near_base_asp_curious_her", data: [docs/data/near_base_asp_curious_her_2000ep],
    episode: 2000, seeds: 5, loop: vectorised, column: eval_success_hard, verdict: "not in the thesis"}

  # Fig. 6.2, rerun 2026-12-22 (issue 41)
  fig6.2_time: {figure: "Fig. 6.2", label: "1-D point mass, ASP, time reward", config: configs/pointmass_1d_time.yaml,
    data: [docs/data/pointmass_1d_time_400ep], episode: 400, seeds: 5, loop: faithful, covers: [fig6.2],
    thesis: {reading: "clearly outperforms the two other reward structures", section: "§6.5.1"},
    verdict: "not seen: the lowest mean, within noise of both (its comparisons)"}
  fig6.2_sparse: {figure: "Fig. 6.2", label: "1-D point mass, ASP, sparse reward", config: configs/pointmass_1d_sparse.yaml,
    data: [docs/data/pointmass_1d_sparse_400ep], episode: 400, seeds: 5, loop: faithful,
    thesis: {reading: "below the time reward: Alice converges on one edge of the goal space", section: "§6.5.1"},
    verdict: "see its comparisons"}
  fig6.2_sparse_window: {figure: "Fig. 6.2", label: "1-D point mass, ASP, sparse reward + dynamic windowing",
    config: configs/pointmass_1d_sparse_window.yaml, data: [docs/data/pointmass_1d_sparse_window_400ep], episode: 400,
    seeds: 5, loop: faithful, thesis: {reading: "dynamic windowing does not improve the results", section: "§6.5.1"},
    verdict: "see its comparison with the sparse reward"}

  # issue 40 (a): the UR3e and an open box, pre-registered in docs/preregistration/box.md
  box_her: {figure: "–", label: "box: HER", config: "box_her", data: [docs/data/box_her_2000ep],
    episode: 2000, seeds: 5, loop: "–", column: eval_success_hard, verdict: "not in the thesis"}
  box_her_focus: {figure: "–", label: "box: HER + failure-weighted goals", config: "box_her_focus",
    data: [docs/data/box_her_focus_2000ep], episode: 2000, seeds: 5, loop: "–", column: eval_success_hard,
    verdict: "not in the thesis"}

  # issue 42 item 4: the same config without and with td3.obs_norm=true td3.n_step=3, on today's code, one after the other
  asp_4000: {figure: "–", label: "sparse ASP", config: "ur3e_sparse_asp + train.episodes=4000",
             data: [docs/data/ur3e_sparse_asp_4000ep_2026-12-24], episode: 4000, seeds: 5, loop: faithful, verdict: "not in the thesis"}
  asp_opts_4000: {figure: "–", label: "sparse ASP + obs_norm, n_step 3",
                  config: "ur3e_sparse_asp + train.episodes=4000 td3.obs_norm=true td3.n_step=3",
                  data: [docs/data/ur3e_sparse_asp_obsnorm_nstep3_4000ep_2026-12-24], episode: 4000, seeds: 5,
                  loop: faithful, verdict: "not in the thesis"}
  window_4000: {figure: "–", label: "windowed ASP", config: "ur3e_sparse_asp_window + train.episodes=4000",
                data: [docs/data/ur3e_sparse_asp_window_4000ep_2026-12-24], episode: 4000, seeds: 5,
                loop: faithful, verdict: "not in the thesis"}
  window_opts_4000: {figure: "–", label: "windowed ASP + obs_norm, n_step 3",
                     config: "ur3e_sparse_asp_window + train.episodes=4000 td3.obs_norm=true td3.n_step=3",
                     data: [docs/data/ur3e_sparse_asp_window_obsnorm_nstep3_4000ep_2026-12-24], episode: 4000, seeds: 5,
                     loop: faithful, verdict: "not in the thesis"}
  dense_asp_100_short: {figure: "–", label: "dense ASP at 100 (a 300-episode run, shortened)",
                        config: "ur3e_dense_asp + train.episodes=300",
                        data: [docs/data/ur3e_dense_asp_300ep_shortened_2026-12-24], episode: 100, seeds: 5,
                        loop: faithful, verdict: "not in the thesis"}
  dense_asp_opts_100_short: {figure: "–", label: "dense ASP + obs_norm, n_step 3 at 100 (shortened)",
                             config: "ur3e_dense_asp + train.episodes=300 td3.obs_norm=true td3.n_step=3",
                             data: [docs/data/ur3e_dense_asp_obsnorm_nstep3_300ep_shortened_2026-12-24], episode: 100,
                             seeds: 5, loop: faithful, verdict: "not in the thesis"}
  dense_asp_300_short: {figure: "–", label: "dense ASP at 300 (shortened)", config: "ur3e_dense_asp + train.episodes=300",
                        data: [docs/data/ur3e_dense_asp_300ep_shortened_2026-12-24], episode: 300, seeds: 5,
                        loop: faithful, verdict: "not in the thesis"}
  dense_asp_opts_300_short: {figure: "–", label: "dense ASP + obs_norm, n_step 3 at 300 (shortened)",
                             config: "ur3e_dense_asp + train.episodes=300 td3.obs_norm=true td3.n_step=3",
                             data: [docs/data/ur3e_dense_asp_obsnorm_nstep3_300ep_shortened_2026-12-24], episode: 300,
                             seeds: 5, loop: faithful, verdict: "not in the thesis"}
  dense_asp_4000: {figure: "–", label: "dense ASP at 4,000",
                   config: "ur3e_dense_asp + train.episodes=4000",
                   data: [docs/data/ur3e_dense_asp_4000ep_2026-12-24_seeds01, docs/data/ur3e_dense_asp_4000ep_2026-12-25_seeds234],
                   episode: 4000, seeds: 5, loop: faithful, verdict: "not in the thesis"}
  dense_asp_opts_4000: {figure: "–", label: "dense ASP + obs_norm, n_step 3 at 4,000",
                        config: "ur3e_dense_asp + train.episodes=4000 td3.obs_norm=true td3.n_step=3",
                        data: [docs/data/ur3e_dense_asp_obsnorm_nstep3_4000ep_2026-12-25_seeds01,
                               docs/data/ur3e_dense_asp_obsnorm_nstep3_4000ep_2026-12-25_seed2,
                               docs/data/ur3e_dense_asp_obsnorm_nstep3_4000ep_2026-12-25_seeds34],
                        episode: 4000, seeds: 5, loop: faithful, verdict: "not in the thesis"}
  dense_random_opts_4000: {figure: "–", label: "dense random goals + obs_norm, n_step 3 at 4,000",
                           config: "ur3e_dense_random + train.episodes=4000 td3.obs_norm=true td3.n_step=3",
                           data: [docs/data/ur3e_dense_random_obsnorm_nstep3_4000ep_2026-12-25_seeds01,
                                  docs/data/ur3e_dense_random_obsnorm_nstep3_4000ep_2026-12-25_seeds23,
                                  docs/data/ur3e_dense_random_obsnorm_nstep3_4000ep_2026-12-25_seed4],
                           episode: 4000, seeds: 5, verdict: "not in the thesis"}
  vds_4000: {figure: "–", label: "VDS, sparse ASP's Bob", config: "docs/data/ur3e_sparse_vds_4000ep_2026-12-24/config.yaml",
             data: [docs/data/ur3e_sparse_vds_4000ep_2026-12-24], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  vds_opts_4000: {figure: "–", label: "VDS + obs_norm, n_step 3",
                  config: "docs/data/ur3e_sparse_vds_obsnorm_nstep3_4000ep_2026-12-24/config.yaml",
                  data: [docs/data/ur3e_sparse_vds_obsnorm_nstep3_4000ep_2026-12-24], episode: 4000, seeds: 5,
                  verdict: "not in the thesis"}
  mega_4000: {figure: "–", label: "MEGA, sparse ASP's Bob", config: "docs/data/ur3e_sparse_mega_4000ep_2026-12-24/config.yaml",
             data: [docs/data/ur3e_sparse_mega_4000ep_2026-12-24], episode: 4000, seeds: 5, verdict: "not in the thesis"}
  mega_opts_4000: {figure: "–", label: "MEGA + obs_norm, n_step 3",
                  config: "docs/data/ur3e_sparse_mega_obsnorm_nstep3_4000ep_2026-12-24/config.yaml",
                  data: [docs/data/ur3e_sparse_mega_obsnorm_nstep3_4000ep_2026-12-24], episode: 4000, seeds: 5,
                  verdict: "not in the thesis"}

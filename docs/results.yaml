# The registry of reported experiments (issue 41): `asp-jax report` writes RESULTS.md's generated tables
# from it and docs/data; `asp-jax report --check` fails where they differ, where a required row has no
# experiment, or where a row's data lack its seeds or episode (asp_jax/report.py).
#
# An experiment: figure (the thesis's), label, config, data (directories under docs/data; seed pieces of
# one config combine), episode (compared there), seeds, loop (faithful: the thesis's one PPO update per
# episode and its STOP step, issue 18; vectorised: one update per iteration; "–": no Alice), thesis
# (reading, section, and value where the thesis's text gives a number: the verdict is then computed from
# the CI), verdict (where there is no number; it may only describe the row, a comparison goes in a
# table's compare list), covers (required ids it answers besides its own).

required: [fig6.2, fig6.4, fig6.7, fig6.9, fig7.1, fig7.4, fig7.6, fig7.8]
dropped:
  fig6.2: "no data directory in docs/data (the 1-D runs of 2026-12-13 kept only their summaries); to be rerun (issue 41)"

tables:
  summary:
    title: "Evaluation success on the 20 evaluation goals (thesis §7.1; the point mass: its own evaluation), 5 seeds per row"
    rows: [fig6.4_default, fig6.4_two_alices, fig6.7_random_init, fig6.7_random_goals, fig6.9_asp, fig6.9_bc,
           fig7.1_dense_random, fig7.1_dense_asp, fig7.1_dense_asp_bc, fig7.4_random, fig7.4_asp, fig7.4_asp_bc,
           fig7.6_window, fig7.6_window_randgoal, fig7.8_her]
    compare:
      - [fig6.4_two_alices, fig6.4_default]
      - [fig6.7_random_init, fig6.7_random_goals]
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
    label: "2-D point mass, two Alices taking turns"
    config: configs/pointmass_2d_two_alices.yaml
    data: [docs/data/pointmass_2d_two_alices_iteration]
    episode: 4000
    seeds: 5
    loop: vectorised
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
    thesis: {reading: "improves on random goals, not a good performance: ~0.2, a reading of the figure as described (no number in the text)", section: "§7.3.2", value: 0.2}
  fig7.4_asp_bc:
    figure: "Fig. 7.4"
    label: "UR3e sparse, ASP + BC"
    config: configs/ur3e_sparse_asp_bc.yaml
    data: [docs/data/ur3e_sparse_asp_bc_faithful_4000ep]
    episode: 4000
    seeds: 5
    loop: faithful
    thesis: {reading: "~0.2, a reading of the figure as described (no number in the text)", section: "§7.3.2", value: 0.2}
  fig7.6_window:
    figure: "Fig. 7.6"
    label: "UR3e sparse, ASP + dynamic windowing"
    config: configs/ur3e_sparse_asp_window.yaml
    data: [docs/data/ur3e_sparse_asp_window_faithful_4000ep]
    episode: 4000
    seeds: 5
    loop: faithful
    covers: [fig7.6]
    thesis: {reading: "~0.4, a reading of the figure as described (no number in the text)", section: "§7.3.2", value: 0.4}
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
    config: configs/ur3e_sparse_her.yaml
    data: [docs/data/ur3e_sparse_her]
    episode: 4000
    seeds: 5
    covers: [fig7.8]
    thesis: {reading: "stagnates around 0.8 (HER's training success, the thesis's metric for HER)", section: "§7.3.3", value: 0.8}

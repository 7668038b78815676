"""The ``asp-jax`` command line.

``asp-jax train CONFIG [--seeds N] [--out DIR] [--set k=v ...]`` is the main job; ``--resume DIR``
continues a run from its last checkpoint. ``config`` validates and prints a resolved config, ``envs``
lists environments; ``eval``, ``plot`` and ``render`` read run directories.

User errors (bad config, unreadable file, mismatched checkpoint) print one line to stderr and exit 2.
Ctrl-C prints one line and exits 130 at once (``console``).

The commands import the package's modules when they run, not here: ``--devices`` and ``--coordinator``
must reach XLA before anything touches jax's backends, and ``asp-jax config`` / ``--help`` stay fast.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from asp_jax.errors import UserError


def _load_config(args):
    from asp_jax import config as C

    overrides = list(args.overrides)
    if getattr(args, "seeds", None) is not None:
        overrides.append(f"train.seeds={args.seeds}")
    if getattr(args, "seed_ids", None) is not None:
        try:
            ids = [int(x) for x in args.seed_ids.split(",") if x.strip()]
        except ValueError:
            raise UserError(f"--seed-ids {args.seed_ids!r}: expected seed indices like 0,1 or 3,4") from None
        overrides.append(f"train.seed_ids=[{', '.join(map(str, ids))}]")
    return C.load(args.config, overrides)


AUTO_HOST_DEVICES = 8


def _episode_list(text: str) -> tuple[int, ...]:
    """``--at 4000,10000``: positive episode counts."""
    try:
        out = tuple(int(v) for v in text.split(",") if v.strip())
    except ValueError:
        out = ()
    if not out or min(out) < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: expected episode counts like 4000,10000")
    return out


def _auto_host_devices(n: int) -> None:
    """One CPU device per seed (or sweep trial), at most ``AUTO_HOST_DEVICES``, unless ``XLA_FLAGS`` sets a
    device count itself or jax is already running (e.g. called from Python after other work)."""
    import os

    from asp_jax import sharding

    if sharding.DEVICE_FLAG in os.environ.get("XLA_FLAGS", ""):
        return
    try:
        sharding.set_host_devices(max(1, min(n, AUTO_HOST_DEVICES)))
    except RuntimeError:
        pass  # keep the devices jax already has


def _start_devices(args, seeds: int) -> None:
    """``--devices`` and ``--coordinator``: both must take effect before jax creates its backends.

    Without ``--devices`` a single-process run asks XLA for one CPU device per seed (at most
    ``AUTO_HOST_DEVICES``): on CPU each device runs its seeds on its own thread, which measured 1.6x
    faster than one device for 4-5 seeds on 2 cores (bench/README.md); on GPUs the flag has no effect
    and the seeds go over the GPUs. ``XLA_FLAGS`` with a device count of its own wins."""
    from asp_jax import sharding

    multi = (args.coordinator, args.num_processes, args.process_id)
    if args.devices is None and all(v is None for v in multi):
        _auto_host_devices(seeds)
    if args.devices is not None:
        if args.devices < 1:
            raise UserError(f"--devices {args.devices}: must be >= 1")
        try:
            sharding.set_host_devices(args.devices)  # CPU: expose that many host devices (no effect on GPUs)
        except RuntimeError as e:
            raise UserError(str(e)) from None
    if any(v is not None for v in multi):
        if any(v is None for v in multi):
            raise UserError("a multi-process run needs all of --coordinator HOST:PORT, --num-processes N, "
                            "--process-id I")
        if not 0 <= args.process_id < args.num_processes:
            raise UserError(f"--process-id {args.process_id}: must be in 0..{args.num_processes - 1}")
        import jax

        jax.distributed.initialize(coordinator_address=args.coordinator, num_processes=args.num_processes,
                                   process_id=args.process_id)


def _saved_seeds(run_dir: Path) -> int:
    from asp_jax import rundir

    try:
        return rundir.num_seeds(rundir.read_config(run_dir))
    except UserError:
        return 1  # resume() reports the problem


def cmd_train(args) -> int:
    if args.resume is not None:
        if args.config is not None or args.overrides or args.seeds is not None or args.seed_ids is not None:
            raise UserError("--resume DIR continues a run with its saved config; give no CONFIG, --set or --seeds "
                            "(--episodes M extends it)")
        if args.episodes is not None and args.episodes < 1:
            raise UserError(f"--episodes {args.episodes}: must be >= 1")
    elif args.config is None:
        raise UserError("train needs a CONFIG (or --resume DIR)")
    elif args.episodes is not None:
        raise UserError("--episodes extends a run given with --resume DIR; for a new run use --set train.episodes=M")
    cfg = None if args.resume is not None else _load_config(args)  # validate before starting anything
    from asp_jax import rundir

    seeds = rundir.num_seeds(cfg) if cfg is not None else _saved_seeds(args.resume)
    _start_devices(args, seeds)
    from asp_jax import train
    from asp_jax.apps import tensorboard

    per_process = None if args.devices is None else args.devices
    if args.num_processes is not None and per_process is not None:
        per_process *= args.num_processes  # --devices counts this process's devices
    out = args.resume if cfg is None else Path(args.out or train.default_run_dir(cfg))
    board = tensorboard.TensorBoard(out) if args.tensorboard else None
    progress_fn = train.chain(None if args.no_progress else train.BAR, board)
    try:
        if cfg is None:
            summary = train.resume(args.resume, progress_fn, devices=per_process, split_episodes=args.split_episodes,
                                   episodes=args.episodes)
        else:
            summary = train.run(cfg, out, progress_fn, devices=per_process, split_episodes=args.split_episodes)
    finally:
        if board is not None:
            board.close()
    if train.is_main_process():
        if not args.no_plots:
            summary["plots"] = _plots(out)
        _print_summary(summary)
    return 0


def _plots(run_dir: Path) -> list[str]:
    from asp_jax.apps import plots

    return [str(p) for p in plots.plot_runs([run_dir], run_dir / "plots")]


def _print_summary(summary: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"asp-jax: {summary.get('name', '')}", show_header=False)
    for k, v in summary.items():
        if k != "plots":
            t.add_row(k, f"{v:.3f}" if isinstance(v, float) else str(v))
    console = Console()
    console.print(t)
    for p in summary.get("plots", []):
        console.print(f"plot: {p}")


def cmd_sweep(args) -> int:
    from asp_jax.apps import sweep

    if args.trials < 1:
        raise UserError(f"--trials {args.trials}: must be >= 1")
    cfg = _load_config(args)
    # one CPU device per program seed, as in 'train': a trial's seeds, or the trials of a group
    own_program = args.seeds_per_trial > 1 or args.objective == "time"
    _auto_host_devices(args.seeds_per_trial if own_program else args.trials)
    out = args.out or Path("runs") / f"sweep-{cfg.name}"
    summary = sweep.run(cfg, out, trials=args.trials, space_name=args.space, rng_seed=args.sample_seed,
                        rank_last=args.rank_last, progress=not args.no_progress, grid=args.grid,
                        seeds_per_trial=args.seeds_per_trial, objective=args.objective, target=args.target,
                        budget_s=args.budget_s, stop_at_target=args.stop_at_target)
    sweep.print_ranking(summary)
    return 0


def cmd_config(args) -> int:
    from asp_jax import config as C
    from asp_jax.apps import configs

    if args.fields:
        for name, default, allowed, doc in configs.field_docs():
            print(f"{name:32s} default={default!r:12s} {allowed:30s} {doc}")
        return 0
    if args.config is None:
        raise UserError("config needs a CONFIG file (or --fields)")
    if args.migrate:
        notes = configs.migrate_file(args.config)
        print("\n".join(f"{args.config}: {n}" for n in notes) if notes else f"{args.config}: already in today's layout")
        return 0
    print(C.dump(_load_config(args)), end="")
    return 0


def cmd_envs(args) -> int:
    from asp_jax import envs

    for name in envs.names():
        print(name)
    return 0


def cmd_eval(args) -> int:
    from asp_jax.apps import eval_cmd

    eval_cmd.main(args.run_dirs, episodes=args.goals, out_json=args.json)
    return 0


def cmd_plot(args) -> int:
    from asp_jax.apps import plots

    for d in args.run_dirs:
        if not (d / "metrics.csv").is_file():
            raise UserError(f"{d}: no metrics.csv here; is this a run directory written by 'asp-jax train'?")
    if (args.at or args.metric != "eval_success" or args.compare) and not args.table:
        raise UserError("--at, --metric and --compare choose what --table prints; add --table (figures take none)")
    if args.metric not in plots.table_columns():
        raise UserError(f"--metric {args.metric}: not a metrics.csv column; expected one of "
                        f"{', '.join(plots.table_columns())}")
    if args.table:
        rows = plots.summary_table(list(args.run_dirs), tuple(args.at), column=args.metric)
        print(plots.markdown_table(rows, tuple(args.at), compare=args.compare))
        return 0
    out = args.out or (args.run_dirs[0] / "plots")
    for p in plots.plot_runs(list(args.run_dirs), out):
        print(p)
    return 0


def cmd_render(args) -> int:
    from asp_jax.apps import rollout_video

    print(rollout_video.render_run(args.run_dir, args.out, episodes=args.episodes, seed=args.seed))
    return 0


def cmd_report(args) -> int:
    from asp_jax.apps import report

    issues = report.run(args.registry, args.results, check=args.check)
    for line in issues:
        print(line, file=sys.stderr)
    if issues:
        return 1
    print(f"{args.results}: tables {'match the data' if args.check else 'written'} ({args.registry})")
    return 0


BENCHES = {"env": "bench_env.py", "learner": "bench_learner.py", "learners": "validate_learners.py",
           "sb3": "bench_gym_vs_sb3.py", "seeds": "bench_seeds.py", "program": "bench_program.py",
           "learning": "check_learning.py"}


def cmd_bench(args) -> int:
    import subprocess

    bench_dir = Path(__file__).resolve().parent.parent / "bench"
    script = bench_dir / BENCHES[args.name]
    if not script.is_file():
        raise UserError(f"{script}: benchmark script not found (benchmarks run from a source checkout)")
    return subprocess.call([sys.executable, str(script), *args.bench_args])


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="asp-jax",
        description="Vectorised goal curricula (asymmetric self-play, random goals, HER) in JAX/MJX.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("train", help="train an experiment (all seeds in one compiled program)")
    p.add_argument("config", type=Path, nargs="?", help="experiment YAML, e.g. configs/default.yaml")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config field, e.g. --set td3.actor_lr=3e-4 (repeatable)")
    p.add_argument("--seeds", type=int, help="number of seeds (overrides train.seeds)")
    p.add_argument("--seed-ids", metavar="I,J", help="train only these seed indices of the config (train.seed_ids), "
                                                      "e.g. --seed-ids 3,4 for the last two of 5; plot combines "
                                                      "the run directories")
    p.add_argument("--out", type=Path, help="run directory (default runs/<name>-<timestamp>)")
    p.add_argument("--resume", type=Path, metavar="DIR", help="continue the run in DIR from its last checkpoint")
    p.add_argument("--episodes", type=int, metavar="M",
                   help="with --resume: train until M episodes per seed (extends a finished or interrupted run; "
                        "equals a run started with M episodes)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar (log lines instead)")
    p.add_argument("--no-plots", action="store_true", help="do not write plots at the end")
    p.add_argument("--tensorboard", action="store_true",
                   help="also write TensorBoard scalars (every metrics column) into DIR/tensorboard")
    p.add_argument("--devices", type=int, metavar="N",
                   help="split the seeds over N devices of this process (default: all jax sees; on CPU this "
                        "exposes N host devices, each running its share of the seeds on its own thread); "
                        "uses the largest divisor of the seed count <= N")
    p.add_argument("--split-episodes", action="store_true",
                   help="with fewer seeds than devices, also split each seed's parallel episodes over the devices "
                        "left over (same results; slower on CPU so far, see bench/README.md)")
    g = p.add_argument_group("multi-process (jax.distributed; every process runs the same command)")
    g.add_argument("--coordinator", metavar="HOST:PORT", help="address of process 0")
    g.add_argument("--num-processes", type=int, metavar="N")
    g.add_argument("--process-id", type=int, metavar="I")
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("sweep", help="random hyperparameter search (thesis §7.1, Table 7.1 ranges); writes best.yaml",
                       description="Random search: trials sharing static shapes train as one vmapped program.")
    p.add_argument("config", type=Path, help="experiment YAML the trials start from")
    p.add_argument("--trials", type=int, default=30, help="number of trials (thesis: ~30)")
    p.add_argument("--space", default="thesis",
                   help="thesis: every range of Table 7.1; traced: only learning rate, noise, entropy and "
                        "train frequency (one program for all trials); or a YAML file of fields and ranges "
                        "(e.g. configs/sweeps/ur3e_fast.yaml)")
    p.add_argument("--grid", action="store_true", help="every combination of the space's choices, not --trials samples")
    p.add_argument("--seeds-per-trial", type=int, default=1, metavar="N",
                   help="train each trial with N seeds (train.seed ...) as its own program")
    p.add_argument("--objective", default="final", choices=("final", "time"),
                   help="final: rank by eval success; time: by wall-clock seconds (compile included) until the "
                        "mean eval success of a trial's seeds reaches --target")
    p.add_argument("--target", type=float, default=0.8, help="eval success of --objective time (default 0.8)")
    p.add_argument("--budget-s", type=float, metavar="S", help="stop each trial after S seconds")
    p.add_argument("--stop-at-target", action="store_true", help="stop each trial once it reaches --target")
    p.add_argument("--sample-seed", type=int, default=0, help="seed of the random search itself")
    p.add_argument("--rank-last", type=int, default=3, help="rank by mean eval success of the last K evaluations")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--out", type=Path, help="sweep directory (default runs/sweep-<name>)")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("config", help="validate a config and print it resolved")
    p.add_argument("config", type=Path, nargs="?")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--fields", action="store_true", help="list every config field with its allowed values")
    p.add_argument("--migrate", action="store_true", help="rewrite CONFIG, written before teachers had their own "
                                                          "sections, in today's layout (comments kept)")
    p.set_defaults(func=cmd_config, seeds=None)

    p = sub.add_parser("envs", help="list registered environments")
    p.set_defaults(func=cmd_envs)

    p = sub.add_parser("eval", help="evaluate a trained run's checkpoint and print a table")
    p.add_argument("run_dirs", type=Path, nargs="+", metavar="RUN_DIR",
                   help="a run directory, or those of one config trained in seed subsets (--seed-ids)")
    p.add_argument("--goals", type=int, default=20, help="goals per setting (default 20)")
    p.add_argument("--json", type=Path, help="also write the table as JSON here")
    p.set_defaults(func=cmd_eval)

    p = sub.add_parser("plot", help="write PNG figures for one or more run directories")
    p.add_argument("run_dirs", type=Path, nargs="+")
    p.add_argument("--out", type=Path, help="folder for the PNGs (default FIRST_RUN/plots)")
    p.add_argument("--table", action="store_true",
                   help="print a Markdown table of evaluation success, or of --metric (mean ± std over seeds), "
                   "instead of figures")
    p.add_argument("--at", type=_episode_list, default=(), metavar="E,F",
                   help="with --table: also the value at these episodes per seed, e.g. --at 4000,10000")
    p.add_argument("--metric", default="eval_success", metavar="COLUMN",
                   help="with --table: the metrics.csv column to tabulate instead of eval_success, e.g. goal_coverage")
    p.add_argument("--compare", action="store_true",
                   help="with --table: every run against the first, at the last --at episode (exact permutation "
                        "test over seeds, Holm-corrected, and the probability of improvement)")
    p.set_defaults(func=cmd_plot)

    p = sub.add_parser("render", help="video of a trained UR3e run: Bob reaching goals (and Alice proposing them)")
    p.add_argument("run_dir", type=Path)
    p.add_argument("--out", type=Path, required=True, help="video file (.mp4, or .gif)")
    p.add_argument("--episodes", type=int, default=4, help="goals to show (default 4)")
    p.add_argument("--seed", type=int, help="which seed of the run (default: the first)")
    p.set_defaults(func=cmd_render)

    p = sub.add_parser("report", help="write RESULTS.md's tables from docs/results.yaml and docs/data (--check: "
                                      "compare only, non-zero if they differ or a row lacks its data)")
    p.add_argument("--registry", type=Path, default=Path("docs/results.yaml"))
    p.add_argument("--results", type=Path, default=Path("docs/RESULTS.md"))
    p.add_argument("--check", action="store_true", help="write nothing; exit 1 on any difference or problem")
    p.set_defaults(func=cmd_report)

    p = sub.add_parser(
        "bench", help="run a benchmark: env (MJX vs MuJoCo C), learner (TD3 updates vs the CPU's peak), "
                      "learners (vs SB3 on Pendulum), sb3 (HER vs SB3)",
        description="Runs bench/<script>.py; arguments after NAME go to the script (e.g. --quick, --help).",
    )
    p.add_argument("name", choices=sorted(BENCHES))
    p.add_argument("bench_args", nargs=argparse.REMAINDER, help="arguments for the benchmark script")
    p.set_defaults(func=cmd_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except UserError as e:
        print(f"asp-jax: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("asp-jax: interrupted", file=sys.stderr)
        return 130


def console() -> None:
    """The ``asp-jax`` command: ``main``, then exit with its code. After Ctrl-C (code 130) it leaves at once by
    ``os._exit``: a normal interpreter exit waits for the compiled chunk still running in XLA's threads (minutes on
    the UR3e). Nothing saved is lost: the run directory's files and checkpoints are written atomically."""
    code = main()
    if code == 130:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)


if __name__ == "__main__":  # pragma: no cover
    console()

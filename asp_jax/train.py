"""The host loop (thesis Algorithm 1's outer loop): compiles the program once, runs it chunk by chunk, and
between chunks writes metrics, the curriculum and checkpoints into the run directory (``asp_jax.rundir``)
and calls the caller's ``progress_fn`` (by default a progress bar, ``ProgressBar``; ``chain`` combines it
with the CLI's TensorBoard writer, a sweep's or a benchmark's own).

Public API: ``run(cfg, out_dir, progress_fn=...)``, ``run_group`` (a sweep's group of trials),
``resume(run_dir, ...)``, ``restore(run_dir)`` (the
program and state of a run's latest checkpoint, for ``eval``, ``render`` and ``policy.load``), and the
pieces a benchmark composes: ``build_sharded``, ``place``, ``seed_array``, ``init_state``,
``compile_chunk``, ``compiler_options``.

Resume: ``resume(DIR)`` restores the latest checkpoint, drops the metric rows and curriculum files
written after it, and continues; the result equals an uninterrupted run (tested). ``resume(DIR,
episodes=M)`` (``asp-jax train --resume DIR --episodes M``) extends a run to M episodes per seed.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import platform
import sys
import time
from datetime import datetime
from importlib import metadata
from pathlib import Path

import jax
import numpy as np
from jax.experimental import multihost_utils
from jax.sharding import NamedSharding
from jax.sharding import PartitionSpec as P

from asp_jax import _runtime, replay, rundir, sharding
from asp_jax import config as C
from asp_jax.errors import RunError
from asp_jax.program import STATE_LAYOUT, Program, bob_example

PACKAGES = ["asp_jax", "jax", "jaxlib", "mujoco", "mujoco-mjx", "brax", "optax", "flax", "chex", "orbax-checkpoint"]


def versions() -> dict:
    out = {}
    for p in PACKAGES:
        try:
            out[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            out[p] = None
    out |= {"python": platform.python_version(), "machine": platform.machine(), "processor": platform.processor(),
            "devices": [str(d) for d in jax.devices()], "xla_cpu_fusion_emitters_disabled":
            _runtime.fusion_emitters_disabled()}
    return out


def default_run_dir(cfg: C.Config) -> Path:
    return Path("runs") / f"{cfg.name}-{datetime.now().strftime('%Y%m%d-%H%M%S')}"


# ---------------------------------------------------------------------------------------------------

BAR = "bar"  # run's and resume's default progress_fn: a ProgressBar


def run(cfg: C.Config, out_dir: Path | None = None, progress_fn=BAR, devices: int | None = None,
        split_episodes: bool = False) -> dict:
    """Trains ``cfg`` (all seeds in one program) into ``out_dir``; returns the summary.

    ``progress_fn(info) -> bool | None`` is called after every chunk (as Brax's ``progress_fn``) with
    ``info = {"chunk", "chunks", "episodes", "episodes_total", "env_steps", "env_steps_per_second",
    "wall_time", "compile_seconds", "eval_success", "rows"}`` (``eval_success``: one value per seed;
    ``rows``: this chunk's metrics rows). Returning ``False`` stops the run after that chunk, with a
    checkpoint, so ``resume`` can continue it; the summary then says ``"stopped_early": true``. The default
    is a progress bar (``ProgressBar``), ``None`` is silent, and ``chain(ProgressBar(), f)`` does both.

    ``devices``: how many of jax's devices the seed axis is split over (None: all; see ``sharding.train_mesh``);
    the result does not depend on it (tested)."""
    return _start(cfg, out_dir, progress_fn, devices, split_episodes)


def run_group(cfg: C.Config, out_dir: Path, seeds: list[int], init_hook=None, traced_train_freq: bool = False,
              progress_fn=None, devices: int | None = None) -> dict:
    """``run`` for a group of ``asp_jax.apps.sweep``: explicit seed values, and ``init_hook(state, prog) ->
    state`` writing per-seed hyperparameters after init (``traced_train_freq`` when it writes per-seed
    ``train_freq``). The run is marked in ``sweep_group.json`` and cannot be resumed."""
    if len(seeds) != cfg.train.seeds:
        raise ValueError(f"{len(seeds)} seeds given for train.seeds = {cfg.train.seeds}")
    return _start(cfg, out_dir, progress_fn, devices, False, seeds, init_hook, traced_train_freq)


def _start(cfg, out_dir, progress_fn, devices, split_episodes, seeds=None, init_hook=None,
           traced_train_freq=False) -> dict:
    out_dir = Path(out_dir or default_run_dir(cfg))
    prog, mesh = build_sharded(cfg, devices, split_episodes, traced_train_freq)
    # before the run directory exists: a buffer that cannot fit leaves nothing behind
    seeds_here = rundir.num_seeds(cfg) // jax.process_count()
    replay.check_memory(cfg.td3.buffer_size, bob_example(prog.env), seeds=seeds_here,
                        extra=prog.side_buffer_bytes() * seeds_here)
    rundir.create(out_dir, cfg, versions(), write=is_main_process())
    if seeds is not None:
        if is_main_process():
            rundir.write_json(out_dir, "sweep_group.json", {"seeds": [int(s) for s in seeds]})
        seeds = place(np.asarray(seeds, np.int32), mesh)
    else:
        seeds = place(seed_array(cfg), mesh)
    state = init_state(prog, mesh, seeds, init_hook)
    return _loop(prog, state, seeds, out_dir, 0, _progress(progress_fn), mesh=mesh)


def resume(run_dir: Path, progress_fn=BAR, episodes: int | None = None, devices: int | None = None,
           split_episodes: bool = False) -> dict:
    """Continues the run in ``run_dir`` from its latest checkpoint. ``episodes`` (per seed) extends (or
    shortens, down to what the checkpoint holds) the run; nothing else of the saved config can change.
    The program does not depend on the episode total beyond the number of chunks, so a run extended
    from N to M episodes equals a run of M episodes (tested)."""
    run_dir = Path(run_dir)
    cfg = rundir.read_config(run_dir, None if episodes is None else {"train.episodes": episodes})
    if rundir.is_sweep_group(run_dir):
        raise RunError(f"{run_dir}: a group of an 'asp-jax sweep' (per-trial hyperparameters) cannot be resumed")
    prog, mesh = build_sharded(cfg, devices, split_episodes)
    seeds = place(seed_array(cfg), mesh)
    like = jax.eval_shape(jax.vmap(prog.init), seeds)
    like = jax.tree.map(lambda x, sh: jax.ShapeDtypeStruct(x.shape, x.dtype, sharding=sh), like,
                        sharding.leading_axis_sharding(mesh, like))
    state, meta = rundir.restore_checkpoint(run_dir, like, cfg, STATE_LAYOUT, any_episodes=episodes is not None)
    chunk = int(meta["chunk"])
    episodes_done = chunk * cfg.train.eval_every
    if chunk > prog.num_chunks:
        raise RunError(f"{run_dir}: --episodes {cfg.train.episodes} is fewer than the {episodes_done} episodes "
                       f"per seed its checkpoint {chunk} already holds")
    if is_main_process():
        rundir.truncate(run_dir, episodes_done)
        if episodes is not None:
            rundir.write_config(run_dir, cfg)
    return _loop(prog, state, seeds, run_dir, chunk, _progress(progress_fn),
                 wall_offset=float(meta.get("wall_time", 0.0)), mesh=mesh)


def restore(run_dir: Path) -> tuple[Program, object, int]:
    """(Program, vmapped SeedState on the default device, checkpoint chunk) of a run's latest checkpoint."""
    cfg = rundir.read_config(run_dir)
    _runtime.configure_cache()
    prog = Program.build(cfg)
    like = jax.eval_shape(jax.vmap(prog.init), seed_array(cfg))
    state, meta = rundir.restore_checkpoint(run_dir, like, cfg, STATE_LAYOUT)
    return prog, state, int(meta["chunk"])


def seed_array(cfg: C.Config) -> np.ndarray:
    """The run's [S] seed values (``rundir.seed_ids``), to ``place`` on a mesh."""
    return rundir.seed_ids(cfg)


def is_main_process() -> bool:
    """Process 0 writes every file of a run (metrics, curriculum, summary, plots); in a multi-process
    run the others only compute their shards and take part in checkpoints."""
    return jax.process_index() == 0


def build_sharded(cfg: C.Config, devices: int | None, split_episodes: bool = False, traced_train_freq: bool = False):
    """The program and its mesh: seeds over devices and, with ``split_episodes``, each seed's B episodes
    over the devices left over. The episode split gives the same results (tested) but XLA's partitioner
    adds collectives inside the rollouts: 8x slower than one device for the UR3e on CPU (bench/README.md),
    so it is off by default."""
    _runtime.configure_cache()
    prog = dataclasses.replace(Program.build(cfg), traced_train_freq=traced_train_freq)
    mesh = sharding.train_mesh(rundir.num_seeds(cfg), cfg.train.num_envs, devices, split_episodes=split_episodes)
    if mesh.shape["batch"] > 1:
        prog = dataclasses.replace(prog, batch_sharding=NamedSharding(mesh, P("batch")))
    return prog, mesh


def init_state(prog, mesh, seeds, init_hook=None):
    """The vmapped initial state of ``seeds`` (placed with ``place``), born split over ``mesh`` (None:
    the default device); ``init_hook(state, prog) -> state`` runs inside the same compiled function.
    It runs once, so it compiles at XLA's backend optimisation level 0: on CPU LLVM's passes were most of
    its compile time (UR3e fast config, 5 seeds: 15.5 s -> 3.0 s; tiny ASP, 2 Alices: 55.6 s -> 4.4 s;
    AMD EPYC, 2 cores) and its run time is the same (2.7 s)."""
    init = jax.vmap(prog.init)
    if init_hook is not None:
        init = lambda s, f=init: init_hook(f(s), prog)
    shard = None if mesh is None else sharding.leading_axis_sharding(mesh, jax.eval_shape(init, seeds))
    with _runtime.serial_cpu_qr():
        fn = jax.jit(init, out_shardings=shard).lower(seeds).compile(compiler_options=INIT_COMPILER_OPTIONS)
    return fn(seeds)


INIT_COMPILER_OPTIONS = {"xla_backend_optimization_level": 0}


def place(x, mesh):
    """``x`` (host values, identical in every process) split on its leading axis over ``mesh``."""
    host = jax.tree.map(np.asarray, x)
    shard = sharding.leading_axis_sharding(mesh, host)
    return jax.tree.map(lambda a, sh: jax.make_array_from_callback(a.shape, sh, lambda idx, a=a: a[idx]), host, shard)


def fetch(tree):
    """Host (NumPy) copy of a sharded pytree; gathers the other processes' shards in a multi-process run."""
    if jax.process_count() > 1:
        return multihost_utils.process_allgather(tree, tiled=True)
    return jax.device_get(tree)


def compiler_options(cfg: C.Config) -> dict:
    """Per-program XLA options. On CPU, the fusion emitters make MJX's step ~100x slower under ``vmap``
    (``asp_jax._runtime`` turns them off process-wide) and the UR3e's rollouts with the ``fast`` chain
    physics ~23x slower (B = 20: 5.2 s against 0.23 s per iteration's rollouts, 5.6 s against 0.13 s per
    evaluation; ``bench/bench_compile.py``), but Bob's updates ~1.4x faster, so ``auto`` enables them for
    every program but the UR3e's (bench/README.md, "Compile time, part by part"), and for none where
    ``XLA_FLAGS`` sets backend optimisation level 0 (chosen for short compiles, as the tests do: the tiny
    ASP program compiles in 30 s instead of 48 s without them, AMD EPYC, 2 loaded cores). Where jaxlib
    no longer has the option (0.11 and later), there is nothing to choose."""
    if jax.default_backend() != "cpu" or not _runtime.fusion_emitters_option_known():
        return {}
    mode = cfg.train.cpu_fusion_emitters
    if mode == "auto":
        mode = "disabled" if cfg.env.name == "ur3e" or _runtime.compile_time_first() else "enabled"
    return {"xla_cpu_use_fusion_emitters": mode == "enabled"}


def compile_chunk(prog, state, seeds, mesh=None):
    """AOT-compiles the vmapped chunk once; the compiled object cannot retrace or recompile. With a
    ``mesh``, the seed axis of the state, the seeds and every output is split over its devices (seeds
    are independent, so XLA partitions the program with no communication). The seconds returned count
    tracing, lowering and compiling (before 2026-12-23 a sharded run's ``compile_seconds`` left out its
    first trace: 20 s of the fast config's 60 s with 5 seeds)."""
    t0 = time.perf_counter()
    split_batch = prog.batch_sharding is not None
    chunk = jax.vmap(prog.chunk, spmd_axis_name="seeds" if split_batch else None)
    if mesh is None or mesh.size == 1:
        fn = jax.jit(chunk, donate_argnums=0)
    else:  # one sharding for every leaf (all have the seed axis first)
        seed_axis = sharding.seed_axis_sharding(mesh)
        fn = jax.jit(chunk, in_shardings=seed_axis, out_shardings=seed_axis, donate_argnums=0)
    with _runtime.serial_cpu_qr():
        compiled = fn.lower(state, seeds).compile(compiler_options=compiler_options(prog.cfg))
    return compiled, time.perf_counter() - t0


def _loop(prog, state, seeds, out_dir: Path, start_chunk: int, progress_fn, wall_offset: float = 0.0,
          mesh=None) -> dict:
    cfg = prog.cfg
    main = is_main_process()
    with getattr(progress_fn, "compiling", contextlib.nullcontext)():
        compiled, compile_s = compile_chunk(prog, state, seeds, mesh)
    seeds_np = np.asarray(fetch(seeds))
    rows = rundir.read_rows(out_dir) if main else []
    steps_at_start = int(np.sum(fetch(jax.jit(jax.vmap(prog.total_env_steps))(state))))
    t_start = time.perf_counter()
    steps_run = 0
    stopped = False
    ckpt_every = cfg.train.checkpoint_every
    for c in range(start_chunk, prog.num_chunks):
        state, out = compiled(state, seeds)
        out = fetch(out)
        wall = wall_offset + time.perf_counter() - t_start
        new_rows = rundir.chunk_rows(out, seeds_np, wall, prog.teacher.columns)
        if main:
            rows += new_rows
            rundir.write_rows(out_dir, rows, prog.metric_columns)
            rundir.write_curriculum(out_dir, out, prog.iterations_per_chunk * prog.num_envs)
        # env steps of Bob and the teacher, all seeds, since this process started
        steps_run = int(np.sum(out["env_steps"]) + np.sum(out["teacher_env_steps"])) - steps_at_start
        if progress_fn is not None:
            info = {"chunk": c + 1, "chunks": prog.num_chunks, "episodes": (c + 1) * cfg.train.eval_every,
                    "episodes_total": cfg.train.episodes, "name": cfg.name, "wall_time": wall,
                    "env_steps": np.asarray(out["env_steps"]), "compile_seconds": compile_s,
                    "env_steps_per_second": steps_run / max(time.perf_counter() - t_start, 1e-9),
                    "eval_success": np.asarray(out["eval"]["success"]), "rows": new_rows}
            stopped = progress_fn(info) is False
        last = c + 1 == prog.num_chunks or stopped
        if last or (ckpt_every and (c + 1) % ckpt_every == 0):
            rundir.save_checkpoint(out_dir, c + 1, state, cfg, wall, STATE_LAYOUT)
        if stopped:
            break
    getattr(progress_fn, "close", lambda: None)()
    run_s = time.perf_counter() - t_start
    if not main:
        return {"name": cfg.name, "run_dir": str(out_dir), "process_index": jax.process_index()}
    summary = _summary(cfg, out_dir, rows, compile_s, run_s, steps_run)
    summary["devices"] = 1 if mesh is None else mesh.size
    if stopped:
        summary["stopped_early"] = True
    rundir.write_json(out_dir, "summary.json", summary)
    return summary


def _summary(cfg, out_dir, rows, compile_s, run_s, env_steps_run) -> dict:
    last_ep = max((r["episode"] for r in rows), default=0)
    final = [r["eval_success"] for r in rows if r["episode"] == last_ep]
    return {
        "name": cfg.name, "run_dir": str(out_dir), "seeds": rundir.num_seeds(cfg), "episodes": last_ep,
        "env_steps": int(np.mean([r["env_steps"] for r in rows if r["episode"] == last_ep])) if final else 0,
        "final_eval_success_mean": float(np.mean(final)) if final else math.nan,
        "final_eval_success_std": float(np.std(final)) if final else math.nan,
        "compile_seconds": round(compile_s, 2), "run_seconds": round(run_s, 2),
        "env_steps_per_second": round(env_steps_run / max(run_s, 1e-9), 1),
    }


COMPILING = "compiling the training program (the first run of a config; cached afterwards)"


def _progress(progress_fn):
    return ProgressBar() if progress_fn == BAR else progress_fn


class ProgressBar:
    """The default ``progress_fn``: while the chunk compiles, a spinner with the seconds elapsed; then a
    rich progress bar (episodes per seed, env steps/s, evaluation success mean ± std over seeds). Without a
    terminal, a line before and after compiling and the bar's final state. Only process 0 prints."""

    def __init__(self):
        self.bar = None
        self.tty = sys.stdout.isatty()
        self.enabled = is_main_process()

    @contextlib.contextmanager
    def compiling(self):
        if not self.enabled:
            yield
            return
        t0 = time.perf_counter()
        if self.tty:
            from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

            with Progress(SpinnerColumn(), TextColumn(COMPILING), TimeElapsedColumn(), transient=True) as bar:
                bar.add_task("compile", total=None)
                yield
        else:
            print(COMPILING + " ...", flush=True)
            yield
        print(f"compiled in {time.perf_counter() - t0:.1f} s", flush=True)

    def __call__(self, info: dict) -> None:
        if not self.enabled:
            return
        ev = f"{np.mean(info['eval_success']):.2f}±{np.std(info['eval_success']):.2f}"
        rate = info["env_steps_per_second"]
        if self.bar is None:
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

            self.bar = Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                                TextColumn("episodes  {task.fields[rate]}  eval {task.fields[ev]}"),
                                TimeRemainingColumn())
            self.bar.start()
            self.task = self.bar.add_task(info["name"], total=info["episodes_total"], completed=0, rate="-", ev="-")
        self.bar.update(self.task, completed=info["episodes"], rate=f"{rate:,.0f} env steps/s", ev=ev)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


class chain:  # noqa: N801  (used as a function)
    """``chain(f, g, ...)``: one ``progress_fn`` calling each in turn; ``False`` from any stops the run.
    ``compiling`` and ``close`` reach the members that have them."""

    def __init__(self, *fns):
        self.fns = [_progress(f) for f in fns if f is not None]

    @contextlib.contextmanager
    def compiling(self):
        with contextlib.ExitStack() as stack:
            for f in self.fns:
                if hasattr(f, "compiling"):
                    stack.enter_context(f.compiling())
            yield

    def __call__(self, info: dict) -> bool | None:
        results = [f(info) for f in self.fns]
        return False if any(r is False for r in results) else None

    def close(self) -> None:
        for f in self.fns:
            getattr(f, "close", lambda: None)()

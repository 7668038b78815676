"""Single-task learner validation (Pendulum, ``bench/pendulum.py``) with TD3/DDPG or PPO (thesis §5.3).

Not part of the package: ``asp-jax train`` runs goal curricula only (one compiled program, one host
loop, ``asp_jax.program`` / ``asp_jax.train``) and refuses these configs. This module is the learners'
check against Stable-Baselines3 on Pendulum-v1 (``bench/validate_learners.py``), with SB3's loop
semantics so both sides train alike.

Config: a YAML of the package's sections ``env`` (``name: pendulum``), ``td3``, ``ppo`` and ``train``,
plus this module's own section ``single_task: {agent: td3 | ppo, rollout_steps: N}`` (``Options``);
``load(path)`` / ``from_dict(data)`` give a ``Task``.

API: ``train_single(task, seeds=None) -> summary dict`` (with per-evaluation ``rows``); ``build(task)``
returns the ``SingleProgram`` (``init(seed)``, ``chunk(carry, it0, n)``, ``evaluate``).

All seeds run in one compiled program: ``vmap`` over seeds of a ``lax.scan`` over iterations; the host
loop runs compiled chunks of ``train.eval_every`` episodes per seed, each ending with an evaluation of
the deterministic policy (``train.eval_goals`` episodes from random initial states). Episode length
L = the learner's ``max_steps`` (200 for Pendulum), a truncation: bootstrapped, never terminal.

- TD3 (like SB3's off-policy loop): an *iteration* is one episode in each of the ``train.num_envs`` = E
  slots. After every env step, ``train_freq x E x updates_ratio`` gradient updates (``train_freq_unit:
  step``; must be a whole number) or, with ``episode``, ``train_freq x E x updates_ratio`` updates after
  the iteration. ``td3.learning_starts`` is rounded up to whole iterations: those iterations act
  uniformly at random and do not update (SB3 does the same per step).
- PPO (like SB3's on-policy loop): an iteration is ``single_task.rollout_steps`` steps in each of the E envs
  (auto-reset at the time limit, episodes continue across iterations), then one ``ppo.update``;
  a chunk is the number of iterations that covers ``eval_every`` episodes per seed (rounded up).

Rows: ``seed, episode, env_steps, wall_time, eval_return, eval_return_std, train_return`` (mean return
of the training episodes completed in the chunk) and the learner's losses.
"""
from __future__ import annotations

import dataclasses
import math
import sys
import time
from pathlib import Path
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from asp_jax import _runtime, envs, replay
from asp_jax import config as C
from asp_jax.agents import ppo, td3
from asp_jax.envs import make_from_config

sys.path.insert(0, str(Path(__file__).resolve().parent))
from pendulum import Pendulum  # noqa: E402  (bench/pendulum.py)

envs.register("pendulum", Pendulum)


@dataclasses.dataclass(frozen=True)
class Options:
    """``single_task``: the learner and PPO's rollout length (Table 5.1)."""

    agent: str = C.option("td3", choices=("td3", "ppo"), doc="which learner")
    rollout_steps: int = C.option(2048, lo=1, doc="PPO: steps per env between updates")


@dataclasses.dataclass(frozen=True)
class Task:
    """A single-task run: the package's sections (``cfg``: env, td3, ppo, train) and ``single_task``."""

    cfg: C.Config
    options: Options

    def replace(self, **overrides: Any) -> Task:
        """Dotted overrides, ``single_task.*`` included."""
        own = {k.split(".", 1)[1]: v for k, v in overrides.items() if k.startswith("single_task.")}
        rest = {k: v for k, v in overrides.items() if not k.startswith("single_task.")}
        return Task(self.cfg.replace(**rest) if rest else self.cfg,
                    dataclasses.replace(self.options, **own) if own else self.options)


def from_dict(data: dict, source: str = "<dict>") -> Task:
    data = dict(data)
    options = C.build(Options, data.pop("single_task", {}) or {}, "single_task.", source)
    return Task(C.from_dict(data, source), options)


def load(path: str | Path) -> Task:
    return from_dict({"name": Path(path).stem, **C.read(path)}, str(path))


@struct.dataclass
class Carry:
    key: jax.Array
    learner: Any
    buffer: Any  # replay.ReplayState (TD3) or None
    env_state: Any  # PPO: the E envs' states (episodes continue across iterations); TD3: None
    ep_t: Any  # PPO: [E] steps into the current episode
    ep_ret: Any  # PPO: [E] return so far
    env_steps: jax.Array
    episodes: jax.Array


def _tree_where(c: jax.Array, a: Any, b: Any) -> Any:
    def sel(x, y):
        return jnp.where(c.reshape(c.shape + (1,) * (x.ndim - c.ndim)), x, y)

    return jax.tree_util.tree_map(sel, a, b)


@dataclasses.dataclass(frozen=True)
class SingleProgram:
    cfg: C.Config
    env: Any
    spec: Any
    agent: str
    rollout_steps: int  # PPO
    episode_len: int
    num_envs: int
    iters_per_chunk: int
    num_chunks: int
    warmup_iters: int  # TD3: iterations of random actions without updates
    updates_per_step: int  # TD3, unit step
    updates_per_iter: int  # TD3, unit episode
    capacity: int

    # -- setup ----------------------------------------------------------------------------------
    def init(self, seed: jax.Array) -> Carry:
        key = jax.random.PRNGKey(seed)
        key, k_l, k_env = jax.random.split(key, 3)
        e = self.num_envs
        if self.agent == "td3":
            learner = td3.init(self.spec, k_l)
            buffer = replay.init(self.capacity, self.transition_example(), check=False)
            return Carry(key, learner, buffer, None, None, None, jnp.int32(0), jnp.int32(0))
        learner = ppo.init(self.spec, k_l)
        env_state = jax.vmap(self.env.reset)(jax.random.split(k_env, e))
        z = jnp.zeros((e,))
        return Carry(key, learner, None, env_state, z.astype(jnp.int32), z, jnp.int32(0), jnp.int32(0))

    def transition_example(self) -> td3.Transition:
        f = jnp.float32
        return td3.Transition(
            obs=jnp.zeros(self.env.obs_dim, f), action=jnp.zeros(self.env.action_dim, f),
            reward=jnp.zeros((), f), next_obs=jnp.zeros(self.env.obs_dim, f), terminal=jnp.zeros((), bool),
        )

    # -- TD3 ------------------------------------------------------------------------------------
    def _td3_iteration(self, c: Carry, it: jax.Array) -> tuple[Carry, dict]:
        spec, env, e = self.spec, self.env, self.num_envs
        key, k_reset, k_steps, k_upd = jax.random.split(c.key, 4)
        warmup = it < self.warmup_iters  # unbatched across seeds: lax.cond stays a real branch
        es = jax.vmap(env.reset)(jax.random.split(k_reset, e))

        def update(learner, buffer, key, n):
            return jax.lax.cond(
                warmup,
                lambda: (learner, {"critic_loss": jnp.nan, "q_mean": jnp.nan, "actor_loss": jnp.nan}),
                lambda: td3.update_many(spec, learner, buffer, key, n),
            )

        def step(carry, k):  # COLLECT ONE STEP (+ UPDATES)
            learner, buffer, es, alive, ret, n_steps = carry
            k_act, k_rand, k_up = jax.random.split(k, 3)
            a = jnp.where(
                warmup, jax.random.uniform(k_rand, (e, env.action_dim), minval=-1.0, maxval=1.0),
                td3.act(spec, learner, es.obs, k_act),
            )
            ns = jax.vmap(env.step)(es, a)
            tr = td3.Transition(obs=es.obs, action=a, reward=ns.reward, next_obs=ns.obs, terminal=ns.done)
            buffer = replay.add(buffer, tr, alive)
            ret = ret + jnp.where(alive, ns.reward, 0.0)
            n_steps = n_steps + jnp.sum(alive, dtype=jnp.int32)
            alive = alive & ~ns.done
            m = {}
            if self.updates_per_step:
                learner, m = update(learner, buffer, k_up, self.updates_per_step)
            return (learner, buffer, ns, alive, ret, n_steps), m

        init = (c.learner, c.buffer, es, jnp.ones((e,), bool), jnp.zeros((e,)), jnp.int32(0))
        (learner, buffer, _, _, ret, n_steps), m = jax.lax.scan(
            step, init, jax.random.split(k_steps, self.episode_len)
        )
        m = jax.tree_util.tree_map(jnp.mean, m)
        if self.updates_per_iter:
            learner, m = update(learner, buffer, k_upd, self.updates_per_iter)
        c = c.replace(key=key, learner=learner, buffer=buffer, env_steps=c.env_steps + n_steps,
                      episodes=c.episodes + e)
        out = {"train_return": jnp.mean(ret), "td3_critic_loss": m["critic_loss"],
               "td3_actor_loss": m["actor_loss"], "td3_q": m["q_mean"], "episodes_done": jnp.float32(e)}
        return c, out

    # -- PPO ------------------------------------------------------------------------------------
    def _ppo_iteration(self, c: Carry, it: jax.Array) -> tuple[Carry, dict]:
        spec, env, e, L = self.spec, self.env, self.num_envs, self.episode_len
        key, k_steps, k_upd = jax.random.split(c.key, 3)

        def step(carry, k):  # COLLECT ONE STEP, auto-reset at the time limit
            es, t, ret = carry
            k_act, k_reset = jax.random.split(k)
            a, logp, v = ppo.act(spec, c.learner, es.obs, k_act)
            ns = jax.vmap(env.step)(es, a)
            t1, ret1 = t + 1, ret + ns.reward
            done = ns.done | (t1 >= L)
            boot = ppo.value(spec, c.learner, ns.obs)  # V(s') before the reset: truncation bootstrap
            fresh = jax.vmap(env.reset)(jax.random.split(k_reset, e))
            out = dict(obs=es.obs, action=a, log_prob=logp, value=v, reward=ns.reward, terminal=ns.done,
                       done=done, boot=boot, finished_ret=jnp.where(done, ret1, 0.0))
            carry = (_tree_where(done, fresh, ns), jnp.where(done, 0, t1), jnp.where(done, 0.0, ret1))
            return carry, out

        (es, t, ret), tr = jax.lax.scan(
            step, (c.env_state, c.ep_t, c.ep_ret), jax.random.split(k_steps, self.rollout_steps)
        )
        tr = jax.tree_util.tree_map(lambda x: jnp.swapaxes(x, 0, 1), tr)  # [E, T, ...]
        rollout = ppo.Rollout(
            obs=tr["obs"], action=tr["action"], log_prob=tr["log_prob"], value=tr["value"],
            reward=tr["reward"], mask=jnp.ones(tr["reward"].shape, bool), terminal=tr["terminal"],
            bootstrap_value=tr["boot"], done=tr["done"],
        )
        learner, m = ppo.update(spec, c.learner, rollout, k_upd)
        n_fin = jnp.sum(tr["done"], dtype=jnp.int32)
        c = c.replace(key=key, learner=learner, env_state=es, ep_t=t, ep_ret=ret,
                      env_steps=c.env_steps + e * self.rollout_steps, episodes=c.episodes + n_fin)
        out = {"train_return_sum": jnp.sum(tr["finished_ret"]), "episodes_done": n_fin.astype(jnp.float32),
               "ppo_loss": m["pg_loss"], "ppo_value_loss": m["v_loss"], "ppo_entropy": m["entropy"],
               "ppo_approx_kl": m["approx_kl"], "ppo_clip_frac": m["clip_frac"]}
        return c, out

    # -- chunk and evaluation -------------------------------------------------------------------
    def chunk(self, carry: Carry, it0: jax.Array, n: int) -> tuple[Carry, dict]:
        """``n`` iterations of all seeds (``carry`` has a leading seed axis; ``it0`` is shared), then
        the evaluation; per-seed metrics ``[S]``."""
        iteration = self._td3_iteration if self.agent == "td3" else self._ppo_iteration

        def body(c, it):
            return jax.vmap(iteration, in_axes=(0, None))(c, it)

        carry, m = jax.lax.scan(body, carry, it0 + jnp.arange(n, dtype=jnp.int32))  # m: [n, S]
        if self.agent == "td3":
            out = {"train_return": jnp.mean(m.pop("train_return"), 0)}
        else:
            out = {"train_return": jnp.sum(m.pop("train_return_sum"), 0) / jnp.maximum(
                jnp.sum(m["episodes_done"], 0), 1.0)}
            out["train_return"] = jnp.where(jnp.sum(m["episodes_done"], 0) > 0, out["train_return"], jnp.nan)
        m.pop("episodes_done")
        out |= {k: jnp.nanmean(v, 0) for k, v in m.items()}
        ev = jax.vmap(self.evaluate)(carry.learner, jax.vmap(jax.random.fold_in, (0, None))(carry.key, 7))
        out["eval_return"], out["eval_return_std"] = ev
        out["episode"], out["env_steps"] = carry.episodes, carry.env_steps
        return carry, out

    def evaluate(self, learner: Any, key: jax.Array) -> tuple[jax.Array, jax.Array]:
        """Deterministic policy, ``train.eval_goals`` episodes of L steps from random initial states."""
        n = self.cfg.train.eval_goals
        es = jax.vmap(self.env.reset)(jax.random.split(key, n))

        def policy(obs):
            if self.agent == "td3":
                return td3.act(self.spec, learner, obs)
            return ppo.act(self.spec, learner, obs)[0]

        def step(carry, _):
            es, alive, ret = carry
            ns = jax.vmap(self.env.step)(es, policy(es.obs))
            return (ns, alive & ~ns.done, ret + jnp.where(alive, ns.reward, 0.0)), None

        init = (es, jnp.ones((n,), bool), jnp.zeros((n,)))
        (_, _, ret), _ = jax.lax.scan(step, init, None, self.episode_len)
        return jnp.mean(ret), jnp.std(ret)


def build(task: Task) -> SingleProgram:
    cfg, opt = task.cfg, task.options
    env = make_from_config(cfg.env)
    t, e = cfg.train, cfg.train.num_envs
    if opt.agent == "td3":
        spec = td3.from_config(cfg.td3, env.obs_dim, env.action_dim)
        L = cfg.td3.max_steps
        iters_per_chunk = t.eval_every // e
        num_chunks = math.ceil(t.episodes / t.eval_every)
        rate = cfg.td3.train_freq * e * t.updates_ratio
        per_step = per_iter = 0
        if cfg.td3.train_freq_unit == "step":
            if abs(rate - round(rate)) > 1e-9:
                raise C.ConfigError(
                    f"td3.train_freq x train.num_envs x train.updates_ratio = {rate:g}: single-task TD3 with "
                    "train_freq_unit 'step' needs a whole number of updates per vectorised env step"
                )
            per_step = int(round(rate))
        else:
            per_iter = int(round(rate))
        warmup = math.ceil(cfg.td3.learning_starts / (e * L))
        capacity = min(cfg.td3.buffer_size, t.episodes * L)
    else:
        spec = ppo.from_config(cfg.ppo, env.obs_dim, env.action_dim)
        L = cfg.ppo.max_steps
        # episodes per seed per iteration: E x rollout_steps / L
        iters_per_chunk = max(1, math.ceil(t.eval_every * L / (e * opt.rollout_steps)))
        num_chunks = math.ceil(t.episodes / t.eval_every)
        total = e * opt.rollout_steps
        if total % cfg.ppo.num_minibatches:
            raise C.ConfigError(
                f"ppo.num_minibatches = {cfg.ppo.num_minibatches}: must divide train.num_envs x "
                f"single_task.rollout_steps = {total}"
            )
        per_step = per_iter = warmup = capacity = 0
    return SingleProgram(
        cfg=cfg, env=env, spec=spec, agent=opt.agent, rollout_steps=opt.rollout_steps, episode_len=L, num_envs=e,
        iters_per_chunk=iters_per_chunk, num_chunks=num_chunks, warmup_iters=warmup,
        updates_per_step=per_step, updates_per_iter=per_iter, capacity=capacity,
    )


# ---------------------------------------------------------------------------------------------------
# Host loop


def check_memory(task: Task, seeds: int) -> SingleProgram:
    """``task``'s program, after checking that its replay buffers fit in RAM (``replay.BufferTooLarge``)."""
    prog = build(task)
    if prog.agent == "td3":
        replay.check_memory(prog.capacity, prog.transition_example(), seeds=seeds)
    return prog


def train_single(task: Task, seeds: int | None = None) -> dict:
    """Trains ``seeds`` (default ``train.seeds``) seeds of ``task`` in one program; returns the
    summary with the per-evaluation ``rows`` (one per seed and evaluation)."""
    cfg = task.cfg
    seeds = int(seeds or cfg.train.seeds)
    prog = check_memory(task, seeds)
    seed_ids = jnp.arange(seeds, dtype=jnp.int32) + cfg.train.seed

    t0 = time.perf_counter()
    chunk = jax.jit(prog.chunk, static_argnums=2, donate_argnums=0)
    with _runtime.serial_cpu_qr():  # PPO's orthogonal init under vmap (asp_jax/_runtime.py)
        carry = jax.jit(jax.vmap(prog.init))(seed_ids)
        compiled = chunk.lower(carry, jnp.int32(0), prog.iters_per_chunk).compile()
    compile_s = time.perf_counter() - t0

    rows: list[dict] = []
    run_s, it0, last = 0.0, 0, None
    for _ in range(prog.num_chunks):
        t1 = time.perf_counter()
        carry, out = compiled(carry, jnp.int32(it0))
        out = jax.device_get(out)
        run_s += time.perf_counter() - t1
        it0 += prog.iters_per_chunk
        for s in range(seeds):
            row = {"seed": int(seed_ids[s]), "wall_time": round(compile_s + run_s, 3)}
            rows.append(row | {k: np.asarray(v)[s].item() for k, v in out.items()})
        last = out
    final = np.asarray(last["eval_return"], np.float64)
    env_steps = int(np.asarray(last["env_steps"])[0])
    return {
        "agent": prog.agent, "env": cfg.env.name, "seeds": seeds,
        "episodes_per_seed": int(np.min(last["episode"])),
        "env_steps_per_seed": env_steps, "final_eval_return_mean": float(final.mean()),
        "final_eval_return_std": float(final.std()), "final_eval_returns": final.tolist(),
        "compile_s": round(compile_s, 3), "run_s": round(run_s, 3),
        "env_steps_per_s": round(env_steps * seeds / max(run_s, 1e-9), 1), "rows": rows,
    }

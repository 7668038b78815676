"""The compiled training program for goal curricula (thesis Algorithms 1-3, SPEC §3-§4).

``Program.iteration`` is Algorithm 1 for B parallel slots. The program holds Bob, his replay and the
teacher's state; the curriculum is a teacher of ``asp_jax.curricula`` (``curricula.base.Teacher``: random
goals, ASP, HER, VDS, MEGA) whose hooks propose the goals, learn from Bob's outcome and shape Bob's
minibatches, so the loop never branches on the curriculum nor reads the teacher's state.

One seed's state is a :class:`SeedState`; ``jax.vmap`` over seeds turns the per-seed functions into one
program that trains S seeds at once. ``chunk`` runs ``iterations_per_chunk`` iterations with
``lax.scan`` and then one evaluation, with no host round trip.

Vectorisation semantics (SPEC §4): each seed runs B = ``train.num_envs`` parallel slots. One
*iteration* is one full episode per slot (the teacher's first where it plays one, as ASP's Alice, then
Bob's from the same s0); episode counts are episodes per seed, B per iteration. Bob's gradient updates
per iteration: ``train_freq x B x updates_ratio`` for ``train_freq_unit: episode``; ``train_freq x (Bob's
steps this iteration) x updates_ratio`` for ``step`` (a traced count). Updates start once the buffer
holds ``max(batch_size, learning_starts)`` transitions. The teachers' own semantics are in their modules
(ASP's: ``curricula.asp``).
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from asp_jax import curricula, diversity, replay
from asp_jax.agents import td3
from asp_jax.config import Config, ConfigError
from asp_jax.envs import make_from_config
from asp_jax.evaluate import eval_key, evaluate_bob
from asp_jax.rollout import bob_episode, bob_example, bob_rows  # noqa: F401  (bob_example: the host's too)

# the layout of SeedState that checkpoints hold (checkpoint meta "state_layout"); 1 = before teachers
# held their own state (SeedState.alice, .window, .alice_env_steps, DemoSeedState.demo)
STATE_LAYOUT = 2


@struct.dataclass
class SeedState:
    key: jax.Array
    bob: Any  # td3.TD3State
    buffer: replay.ReplayState  # Bob's replay
    teacher: Any  # the teacher's state (``curricula.base.Teacher.init``; None for random goals and HER)
    iteration: jax.Array  # int32, iterations done
    env_steps: jax.Array  # int32, Bob's env steps so far
    evaluations: jax.Array  # int32, evaluations done
    train_freq: jax.Array  # float32, td3.train_freq (traced, so a sweep can vmap over it)


def to_td3_batch(rows: dict) -> td3.Transition:
    """Bob's input is s || g; ``weight``, ``demo`` and the n-step rows pass through where the minibatch has them."""
    return td3.Transition(
        obs=jnp.concatenate([rows["obs"], rows["goal"]], -1), action=rows["action"], reward=rows["reward"],
        next_obs=jnp.concatenate([rows["next_obs"], rows["goal"]], -1), terminal=rows["terminal"],
        **{k: rows.get(k) for k in td3.OPTIONAL_FIELDS},
    )


@dataclasses.dataclass(frozen=True)
class Program:
    cfg: Config
    env: Any
    bob_spec: Any
    teacher: Any  # curricula.base.Teacher: its hooks; the program never reads the teacher's state
    # NamedSharding of the B axis when each seed's parallel episodes are split over devices (set by the
    # trainer when there are fewer seeds than devices; used under vmap(spmd_axis_name="seeds")), or None
    batch_sharding: Any = None
    # True when a sweep writes per-seed values of td3.train_freq into SeedState (update counts differ per seed)
    traced_train_freq: bool = False

    def _split_batch(self, x):
        if self.batch_sharding is None:
            return x
        return jax.tree.map(lambda a: jax.lax.with_sharding_constraint(a, self.batch_sharding), x)

    @functools.cached_property
    def goal_grid(self) -> diversity.GoalGrid:
        """The grid of the goal-diversity metrics over the env's target goal space."""
        return diversity.goal_grid(self.env, self.cfg.train.goal_grid_cells)

    @classmethod
    def build(cls, cfg: Config) -> Program:
        env = make_from_config(cfg.env)
        bob = td3.from_config(cfg.td3, env.obs_dim + env.goal_dim, env.action_dim)
        teacher = curricula.make(cfg, env, bob)
        if cfg.td3.n_step > 1 and teacher.extra_rows:
            raise ConfigError(f"td3.n_step = {cfg.td3.n_step}: teacher {cfg.curriculum.name!r} appends rows of its "
                              "own to Bob's minibatches, which hold single transitions; use td3.n_step: 1")
        return cls(cfg, env, bob, teacher)

    # -- sizes ------------------------------------------------------------------------------------
    @property
    def num_envs(self) -> int:
        return self.cfg.train.num_envs

    @property
    def iterations_per_chunk(self) -> int:
        return self.cfg.train.eval_every // self.cfg.train.num_envs

    @property
    def num_chunks(self) -> int:
        return -(-self.cfg.train.episodes // self.cfg.train.eval_every)

    @property
    def metric_columns(self) -> tuple[str, ...]:
        """The teacher's columns of metrics.csv (per-chunk counters, then iteration means)."""
        return self.teacher.int_columns + self.teacher.columns

    def side_buffer_bytes(self) -> int:
        """Bytes of one seed's buffers besides its replay: the sum tree of priorities, the teacher's."""
        t = self.cfg.td3
        tree = 4 * 2 ** (int(np.ceil(np.log2(t.buffer_size))) + 1) if t.prioritized else 0
        return tree + self.teacher.side_buffer_bytes()

    # -- init -------------------------------------------------------------------------------------
    def init(self, seed: jax.Array) -> SeedState:
        key = jax.random.PRNGKey(seed)
        key, k_bob, k_teacher = jax.random.split(key, 3)
        zero = jnp.zeros((), jnp.int32)
        return SeedState(
            key=key,
            bob=td3.init(self.bob_spec, k_bob),
            buffer=replay.init(self.cfg.td3.buffer_size, bob_example(self.env), check=False,
                               prioritized=self.cfg.td3.prioritized),
            teacher=self.teacher.init(k_teacher),
            iteration=zero, env_steps=zero, evaluations=zero,
            train_freq=jnp.asarray(self.cfg.td3.train_freq, jnp.float32),
        )

    # -- one iteration ----------------------------------------------------------------------------
    def _initial_states(self, key: jax.Array) -> jax.Array:
        """The teacher's initial states where it chooses them, else the env's (``env.init``)."""
        env, B = self.env, self.num_envs
        chosen = self.teacher.initial_states(key)
        if chosen is not None:
            return chosen
        if self.cfg.env.init == "random":
            return jax.vmap(env.sample_init)(jax.random.split(key, B))
        return jnp.broadcast_to(env.home_init(), (B, env.init_dim))

    def iteration(self, st: SeedState, _=None) -> tuple[SeedState, dict]:
        """One episode per slot of Algorithm 1: the teacher proposes goals, Bob tries to reach them (Alg. 3),
        the teacher learns from the outcome, Bob learns from his replay."""
        env, B, teacher = self.env, self.num_envs, self.teacher
        key, k_init, k_goal, k_reset, k_teach, k_bob, k_learn, k_upd = jax.random.split(st.key, 8)
        inits = self._initial_states(k_init)
        random_goals = jax.vmap(env.sample_goal)(jax.random.split(k_goal, B))
        reset_keys = jax.random.split(k_reset, B)
        # the episodes' inputs carry the B-axis split (if any); XLA propagates it through the rollouts
        inits, random_goals, reset_keys = self._split_batch((inits, random_goals, reset_keys))

        # THE TEACHER PROPOSES GOALS (ASP: Alice's episodes, Alg. 2; else the target goal space)
        goals, from_teacher, record = teacher.propose(st.teacher, st.bob, st.buffer, inits, random_goals,
                                                      reset_keys, k_teach)

        # BOB TRIES TO REACH THEM (Alg. 3), INTO HIS REPLAY
        s_bob = jax.vmap(lambda k, q, g: env.reset(k, init=q, goal=g))(reset_keys, inits, goals)
        act_b = lambda o, k: td3.act(self.bob_spec, st.bob, o, k)
        traj_b, res_b, _ = jax.vmap(
            lambda s, g, k: bob_episode(env, act_b, s, g, self.cfg.td3.max_steps, k)
        )(s_bob, goals, jax.random.split(k_bob, B))
        buffer = replay.add_trajectories(st.buffer, bob_rows(traj_b, res_b, goals), traj_b.mask)
        bob_steps = jnp.sum(res_b.length)

        # THE TEACHER LEARNS FROM THE OUTCOME (ASP: Alice's reward and update, windows, BC)
        t_state, buffer, metrics = teacher.learn(st.teacher, record, from_teacher, res_b, buffer, k_learn)

        # BOB LEARNS FROM HIS REPLAY (minibatches from the teacher: HER relabels, ASP's demonstrations)
        bob, buffer, m_td3 = self.bob_updates(st.bob, buffer, t_state, k_upd, bob_steps, st.train_freq)
        metrics |= {
            "train_success": jnp.mean(res_b.success.astype(jnp.float32)),
            "bob_ep_len": jnp.mean(res_b.length.astype(jnp.float32)),
            "goal": goals, "success": res_b.success, "from_alice": from_teacher,
        } | m_td3
        st = st.replace(key=key, bob=bob, buffer=buffer, teacher=t_state, iteration=st.iteration + 1,
                        env_steps=st.env_steps + bob_steps)
        return st, metrics

    def _num_updates(self, bob_steps: jax.Array, train_freq: jax.Array) -> jax.Array:
        t, B = self.cfg.td3, self.num_envs
        per = B if t.train_freq_unit == "episode" else bob_steps
        return jnp.round(train_freq * self.cfg.train.updates_ratio * per).astype(jnp.int32)

    @property
    def static_updates(self) -> int | None:
        """Bob's updates per iteration when they are a fixed multiple of the policy delay (``episode``
        unit, ``train_freq`` not traced per seed): then every seed's update count stays a multiple of the
        delay, the delay's phase is known statically and ``bob_updates`` runs ``td3.update_block``s.
        None otherwise (the general loop)."""
        t = self.cfg.td3
        if t.train_freq_unit != "episode" or self.traced_train_freq:
            return None
        n = int(np.round(np.float32(t.train_freq) * np.float32(self.cfg.train.updates_ratio) * np.int32(self.num_envs)))
        return n if n % self.bob_spec.policy_delay == 0 else None

    def sample_minibatch(self, buffer, teacher_state, key: jax.Array) -> tuple[dict, jax.Array]:
        """Bob's minibatch of one update and the replay rows it drew: rows of his replay drawn uniformly or by
        priority (with their importance weights, ``replay.sample_prioritized``), made a minibatch by the
        teacher (HER relabels), then the teacher's ``extra_rows`` rows, if any (ASP's demonstrations). A
        field only the extra rows have is zero on the replay's rows; extra rows weigh 1 unless they say."""
        t = self.cfg.td3
        n = self.bob_spec.batch_size - self.teacher.extra_rows
        k_idx, k_rows, k_extra, _ = jax.random.split(key, 4)
        if not isinstance(buffer, replay.PrioritizedReplayState):
            idx, weight = replay.sample_indices(buffer, k_idx, n), None
        else:
            idx, weight = replay.sample_prioritized(buffer, k_idx, n, t.per_beta, t.per_recent, t.per_recent_window)
        rows = self.teacher.minibatch(teacher_state, buffer, idx, k_rows)
        if weight is not None:
            rows = rows | {"weight": weight}
        extra = self.teacher.extra(teacher_state, buffer, k_extra)
        if extra is None:
            return rows, idx
        m = self.teacher.extra_rows
        rows = rows | {k: jnp.zeros((n,) + v.shape[1:], v.dtype) for k, v in extra.items() if k not in rows}
        if weight is not None and "weight" not in extra:
            extra = extra | {"weight": jnp.ones((m,), jnp.float32)}
        return {k: jnp.concatenate([rows[k], extra[k]]) for k in extra}, idx

    def bob_updates(self, bob, buffer, teacher_state, key: jax.Array, bob_steps: jax.Array,
                    train_freq: jax.Array) -> tuple[Any, Any, dict]:
        """Update i of an iteration samples with ``fold_in(key, i)`` in both loops, so they train alike. With
        prioritized replay each update writes its rows' TD errors as their new priorities (a block of
        ``update_block``: after the block), so the buffer comes back with its new priorities."""
        ready = buffer.size >= max(self.bob_spec.batch_size, self.cfg.td3.learning_starts)
        sample = lambda i: jax.random.split(jax.random.fold_in(key, i))
        # the actor's metrics beyond its loss (the imitation loss where the minibatch has demonstrations)
        probe = jax.eval_shape(self.sample_minibatch, buffer, teacher_state, key)[0]
        actor_extra = td3.actor_metric_names(probe)[1:]
        zeros = {k: jnp.float32(0.0) for k in ("critic_loss", "q_mean", "actor_loss", "actor_updated") + actor_extra}
        add = lambda acc, m: {k: acc[k] + m[k] for k in acc}
        n_static, d = self.static_updates, self.bob_spec.policy_delay
        t = self.cfg.td3

        # the loops carry only the priorities (None without prioritized replay), not the replay's rows
        with_tree = lambda tree: buffer if tree is None else buffer.replace(priority=tree)

        def reprioritize(tree, idx, td_abs):
            if tree is None:
                return None
            n = idx.shape[-1]  # the replay's rows come first in a minibatch, any extra rows after them
            buf = replay.set_priorities(with_tree(tree), idx.reshape(-1), td_abs[..., :n].reshape(-1),
                                        t.per_alpha, t.per_eps)
            return buf.priority

        if n_static is not None:
            def block(j, carry):
                bob, acc, tree = carry
                keys = [sample(j * d + r) for r in range(d)]
                drawn = [self.sample_minibatch(with_tree(tree), teacher_state, k_s) for k_s, _ in keys]
                bob, m = td3.update_block(self.bob_spec, bob, [to_td3_batch(r) for r, _ in drawn],
                                          [k for _, k in keys])
                tree = reprioritize(tree, jnp.stack([i for _, i in drawn]), m["td_abs"])
                return bob, add(acc, m | {"actor_updated": jnp.float32(1.0)}), tree

            # under vmap a batched `ready` makes this a select between the two results, once per iteration
            bob, acc, tree = jax.lax.cond(
                ready, lambda b, tr: jax.lax.fori_loop(0, n_static // d, block, (b, zeros, tr)),
                lambda b, tr: (b, zeros, tr), bob, getattr(buffer, "priority", None))
            n = jnp.where(ready, n_static, 0)
        else:
            n = jnp.where(ready, self._num_updates(bob_steps, train_freq), 0)

            def body(i, carry):
                bob, acc, tree = carry
                k_s, k_u = sample(i)
                rows, idx = self.sample_minibatch(with_tree(tree), teacher_state, k_s)
                bob, m = td3.update(self.bob_spec, bob, to_td3_batch(rows), k_u)
                return bob, add(acc, m), reprioritize(tree, idx, m["td_abs"])

            bob, acc, tree = jax.lax.fori_loop(0, n, body, (bob, zeros, getattr(buffer, "priority", None)))
        per_update = jnp.maximum(n, 1).astype(jnp.float32)
        per_actor = jnp.maximum(acc["actor_updated"], 1.0)
        out = {"td3_critic_loss": acc["critic_loss"] / per_update, "td3_q": acc["q_mean"] / per_update,
               "td3_actor_loss": acc["actor_loss"] / per_actor} | {"td3_" + k: acc[k] / per_actor for k in actor_extra}
        out = {k: jnp.where(n > 0, v, jnp.nan) for k, v in out.items()}
        out["td3_updates"] = n
        return bob, with_tree(tree), out

    # -- evaluation and chunks --------------------------------------------------------------------
    def evaluate(self, st: SeedState, seed: jax.Array, index: jax.Array) -> dict:
        policy = lambda o: td3.act(self.bob_spec, st.bob, o)
        return evaluate_bob(
            self.env, policy, eval_key(seed, index), self.cfg.train.eval_goals, self.cfg.td3.max_steps
        )

    def chunk(self, st: SeedState, seed: jax.Array) -> tuple[SeedState, dict]:
        """``iterations_per_chunk`` iterations, then one evaluation. Metrics come back stacked [I, ...];
        ``goals`` holds the diversity of the chunk's training goals (``asp_jax.diversity``)."""
        st, metrics = jax.lax.scan(self.iteration, st, None, length=self.iterations_per_chunk)
        ev = self.evaluate(st, seed, st.evaluations)
        st = st.replace(evaluations=st.evaluations + 1)
        goals = diversity.goal_metrics(self.goal_grid, metrics["goal"].reshape(-1, self.env.goal_dim),
                                       metrics["success"].reshape(-1), metrics["from_alice"].reshape(-1))
        return st, {"iter": metrics, "eval": ev, "goals": goals, "env_steps": st.env_steps,
                    "teacher_env_steps": self.teacher.env_steps(st.teacher),
                    "counters": self.teacher.counters(st.teacher), "episodes": st.iteration * self.num_envs}

    def total_env_steps(self, st: SeedState) -> jax.Array:
        """Bob's and the teacher's env steps of one seed so far."""
        return st.env_steps + self.teacher.env_steps(st.teacher)


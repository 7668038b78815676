"""Asymmetric self-play: Alice's episode, her rewards, dynamic windowing, behavioural cloning.

Thesis Algorithms 1-2, §6.2-6.4 (eqs. 6.1-6.5), SPEC §3.

Alice acts from ``s0`` on ``s || s0`` until STOP or her time limit. Choices made here, where the thesis
leaves room:
- STOP (eq. 6.5) is ``||a||_2 / action_dim < threshold`` on the clipped action, used with the time
  rewards only; with the sparse reward Alice always plays her full (window-limited) episode. With
  ``curriculum.asp.stop: head`` (the thesis's §8 proposal, not in its experiments) STOP is a separate output
  instead: one more action dimension of Alice's Gaussian policy, trained by the same PPO loss, whose
  sample above ``curriculum.asp.stop_head_at`` is STOP; the env gets the other dimensions.
- The STOP decision is a step of Alice's trajectory (it carries her reward, so she can learn when to
  stop) but is not executed in the env. ``t_A`` counts executed moves, as in Algorithm 2.
- Alice's reward sits at her last decision; that step is terminal (no bootstrap).
- ``t_B`` is Bob's number of steps, his time limit if he failed.

As a teacher (``asp_jax.curricula``; the interface is described in ``random_goals``): ``propose`` is
Algorithm 2 for every slot, with Alice ``iteration mod num_alices`` playing all B slots (with
``curriculum.asp.alices: svpg`` every Alice plays B / num_alices slots and all update together by Stein
variational policy gradient, ``ppo.update_svpg``: the thesis's §7.4 proposal) and a random
target-space goal every ``random_goal_every``-th episode (§7.3.4; that slot's trajectory is left out of
Alice's update and of BC); ``learn`` is Algorithm 1's end: Alice's reward (§6.3), her PPO update on
``(0, ..., 0, r_A)``, dynamic windowing (eq. 6.2) and behavioural cloning (§6.4.2): the relabelled
trajectories go into Bob's replay, or with ``curriculum.asp.demo_buffer`` into his demonstration buffer
(``ASPState.demo``; the thesis's proposal of §7.4), of which ``extra`` adds ``demo_batch`` rows to each of
Bob's minibatches for the imitation loss of ``td3``.

Vectorised vs thesis-faithful (issue 18; ``curriculum.asp.alice_updates``, ``window_per``, ``stop_step``): by
default Alice takes one PPO update per iteration on its B episodes, each slot keeps its own window moved
by +-1 per iteration, and the STOP decision is a recorded step. The faithful choices: one update per
episode, B in slot order (``update_per_episode``; the episodes themselves are still played in parallel
by the policy at the iteration's start); one window per seed moved by every episode's outcome in slot
order (``update_seed_window``); STOP not recorded, her reward on her last move (Algorithm 2). Bob's
minibatches are those of random goals (HER-relabelled with ``curriculum.hindsight``).

Counting: episode e of a seed is counted from 1, and ``e mod random_goal_every == 0`` gets the random
goal; windows start at Alice's time limit ``ppo.max_steps``; Alice's update runs ``ppo.epochs`` epochs
of ``ppo.num_minibatches`` minibatches over the iteration's B trajectories (SPEC §4).

The teacher's state (``ASPState``): the Alices' PPO states, the windows, her env steps and the
demonstration buffer; the program never reads it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp
from flax import struct

from asp_jax import replay
from asp_jax.agents import ppo
from asp_jax.config import ConfigError, option
from asp_jax.curricula.base import Teacher
from asp_jax.rollout import bob_example, select


@struct.dataclass
class AliceTrajectory:
    obs: jax.Array  # [T, 2*obs_dim]  s || s0, the policy input
    action: jax.Array  # [T, act_dim]  the sampled (unclipped) action, for PPO's log-probs
    log_prob: jax.Array  # [T]
    value: jax.Array  # [T]
    mask: jax.Array  # [T]  a decision was made at this step
    moved: jax.Array  # [T]  the (clipped) action was executed in the env (not STOP)
    env_obs: jax.Array  # [T, obs_dim]  s before the move (behavioural cloning)
    env_action: jax.Array  # [T, act_dim]  clipped action executed
    env_next_obs: jax.Array  # [T, obs_dim]
    achieved_next: jax.Array  # [T, goal_dim]


def is_stop(action: jax.Array, threshold: float | jax.Array) -> jax.Array:
    """Eq. 6.5: the STOP signal encoded by a small action norm."""
    return jnp.linalg.norm(action, axis=-1) / action.shape[-1] < threshold


def alice_episode(
    env,
    act: Callable[[jax.Array, jax.Array], tuple[jax.Array, jax.Array, jax.Array]],
    state0,
    horizon: int,
    window: jax.Array,
    use_stop: bool,
    stop_threshold: float | jax.Array,
    key: jax.Array,
    stop_head: float | None = None,
) -> tuple[AliceTrajectory, jax.Array, jax.Array]:
    """One episode of Alice. ``act(obs_in, key) -> (action, log_prob, value)``.

    ``window`` (traced, <= horizon) is her current time limit (dynamic windowing, eq. 6.2). With
    ``stop_head`` the policy's last action dimension is the STOP output (STOP where it exceeds
    ``stop_head``) and the others are the move; else STOP is the action norm (eq. 6.5).
    Returns the trajectory, ``t_A`` and the goal ``g`` = achieved goal of her last state.
    """
    obs0 = state0.obs

    def body(carry, inp):
        s, alive = carry
        t, k = inp
        obs_in = jnp.concatenate([s.obs, obs0])
        a, logp, v = act(obs_in, k)
        a_env = jnp.clip(a if stop_head is None else a[:-1], -1.0, 1.0)
        decide = alive & (t < window)
        signal = is_stop(a_env, stop_threshold) if stop_head is None else a[-1] > stop_head
        stop = decide & use_stop & signal
        move = decide & ~stop
        s1 = env.step(s, a_env)
        step = AliceTrajectory(
            obs=obs_in, action=a, log_prob=logp, value=v, mask=decide, moved=move,
            env_obs=s.obs, env_action=a_env, env_next_obs=s1.obs, achieved_next=env.achieved_goal(s1),
        )
        s_next = select(move, s1, s)
        alive_next = move & ~s1.info["nan"]
        return (s_next, alive_next), step

    steps = (jnp.arange(horizon), jax.random.split(key, horizon))
    (final, _), traj = jax.lax.scan(body, (state0, ~state0.info["nan"]), steps)
    t_a = jnp.sum(traj.moved.astype(jnp.int32))
    return traj, t_a, env.achieved_goal(final)


def alice_reward(kind: str, t_a: jax.Array, t_b: jax.Array, bob_success: jax.Array) -> jax.Array:
    """Alice's episode reward (§6.3): ``time`` eq. 6.4, ``time_bounded`` eq. 6.3, ``sparse`` eq. 6.1."""
    t_a = t_a.astype(jnp.float32)
    t_b = t_b.astype(jnp.float32)
    if kind == "time":
        return 0.01 * (t_b - t_a)
    if kind == "time_bounded":
        return jnp.maximum(0.0, 0.01 * (t_b - t_a))
    if kind == "sparse":
        return 1.0 - bob_success.astype(jnp.float32)
    raise ValueError(f"unknown Alice reward {kind!r}")


def last_step_rewards(mask: jax.Array, episode_reward: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Algorithm 1: rewards ``(0, ..., 0, r_A)`` over the valid steps of ``mask`` [..., T].
    Returns (rewards, terminal), both zero on an empty trajectory."""
    n = jnp.sum(mask.astype(jnp.int32), axis=-1, keepdims=True)
    last = (jnp.arange(mask.shape[-1]) == n - 1) & (n > 0)
    return jnp.where(last, episode_reward[..., None], 0.0), last


def update_window(window: jax.Array, bob_success: jax.Array, max_window: int) -> jax.Array:
    """Eq. 6.2: +1 after Bob reached the goal, -1 (at least 1) after he failed; at most the static
    horizon of Alice's scan."""
    return jnp.where(bob_success, jnp.minimum(window + 1, max_window), jnp.maximum(window - 1, 1))


def update_seed_window(window: jax.Array, bob_success: jax.Array, use: jax.Array, max_window: int) -> jax.Array:
    """Eq. 6.2 per episode for one window per seed: the slots' outcomes ``bob_success`` [B] applied in slot
    order (those with ``use``), as the thesis's one-episode-at-a-time loop moves its window."""
    def step(w, x):
        success, u = x
        return jnp.where(u, update_window(w, success, max_window), w), None

    w, _ = jax.lax.scan(step, window, (bob_success, use))
    return w


def update_per_episode(spec, alice, batch, use: jax.Array, key: jax.Array):
    """The thesis's one PPO update per episode: ``ppo.update`` on each slot's trajectory ([1, T]) in slot
    order, skipping slots without ``use`` (a random goal's). Metrics: means over the updates made."""
    def step(a, x):
        one, u, k = x
        new, m = ppo.update(spec, a, jax.tree.map(lambda v: v[None], one), k)
        a = jax.tree.map(lambda n, o: jnp.where(u, n, o), new, a)
        return a, jax.tree.map(lambda v: jnp.where(u, v, 0.0), m)

    alice, ms = jax.lax.scan(step, alice, (batch, use, jax.random.split(key, use.shape[0])))
    n = jnp.maximum(jnp.sum(use), 1)
    return alice, jax.tree.map(lambda v: jnp.sum(v) / n, ms)


def relabel_for_bc(env, traj: AliceTrajectory, goal: jax.Array) -> dict:
    """Alice's executed moves relabelled with her goal ``g`` (behavioural cloning, Algorithm 1), as Bob's
    transitions with the env's reward. The relabelled episode ends at its first success, as Bob's would.
    Returns a dict of ``[T, ...]`` fields in the layout of Bob's replay (see ``asp_jax.train``)."""
    success = env.is_success(traj.achieved_next, goal)  # [T]
    succeeded_before = jnp.cumsum(success.astype(jnp.int32)) - success.astype(jnp.int32) > 0
    mask = traj.moved & ~succeeded_before
    horizon = mask.shape[0]
    length = jnp.sum(mask.astype(jnp.int32))
    return {
        "obs": traj.env_obs,
        "action": traj.env_action,
        "reward": env.compute_reward(traj.achieved_next, goal),
        "next_obs": traj.env_next_obs,
        "terminal": success,
        "goal": jnp.broadcast_to(goal, traj.achieved_next.shape),
        "achieved_next": traj.achieved_next,
        "ep_t": jnp.arange(horizon, dtype=jnp.int32),
        "ep_len": jnp.full((horizon,), length, jnp.int32),
        "mask": mask,
    }


# -- the teacher -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ASPConfig:
    """``curriculum.asp``: Alice's reward, STOP, windowing, behavioural cloning and the thesis-faithful choices
    (Algorithms 1-2, §6.2-6.4, §7.4; the vectorised variant's value first, issue 18). Her learner is ``ppo``."""

    alice_reward: str = option("time", choices=("time", "time_bounded", "sparse"), doc="Alice's reward (§6.2)")
    stop_threshold: float = option(0.2, lo=0.0, doc="STOP when ||a||_2 / action_dim < threshold (time rewards)")
    stop: str = option("norm", choices=("norm", "head"), doc="Alice's STOP: a small action norm (eq. 6.5), or a "
                                                          "separate output of her policy (head; thesis §8)")
    stop_head_at: float = option(2.0, doc="stop: head: STOP where Alice's STOP output exceeds this (her policy starts "
                                          "at mean 0, std 1: 2.3 % per step)")
    dynamic_window: bool = option(False, doc="eq. 6.2: Alice's limit +1 after Bob succeeds, -1 after he fails")
    behaviour_cloning: bool = option(False, doc="relabel Alice's trajectory with g into Bob's buffer if Bob failed")
    demo_buffer: bool = option(False, doc="Alice's relabelled trajectories (as behaviour_cloning) go to a separate "
                                          "demonstration buffer of Bob instead (thesis §7.4; Nair et al. 2018)")
    demo_buffer_size: int = option(100_000, lo=1, doc="demo_buffer: capacity in transitions per seed")
    demo_batch: int = option(8, lo=1, doc="demo_buffer: rows of each of Bob's minibatches from it (of td3.batch_size)")
    random_init: bool = option(False, doc="ASP episodes start from random initial states")
    random_goal_every: int = option(0, lo=0, doc="every k-th episode Bob gets a random goal (0 = never)")
    num_alices: int = option(1, lo=1, doc="several Alices (see alices)")
    alices: str = option("turns", choices=("turns", "svpg"),
                         doc="several Alices take turns, one playing all slots of an iteration (§6.5), or all play "
                             "(num_envs / num_alices slots each) and update together by Stein variational policy "
                             "gradient, kept apart by its kernel (svpg; the thesis's §7.4 proposal, Liu et al. 2017)")
    svpg_temperature: float = option(1.0, lo=0.0, lo_open=True,
                                     doc="svpg: alpha, the PPO gradients are divided by it (larger: more repulsion)")
    alice_updates: str = option("iteration", choices=("iteration", "episode"),
                                doc="Alice's PPO updates: one per iteration on its B episodes (vectorised), or one per "
                                    "episode, B in slot order (the thesis: one per episode)")
    window_per: str = option("slot", choices=("slot", "seed"),
                             doc="dynamic windowing: one window per slot moved by that slot's episodes (vectorised), "
                                 "or one per seed moved by every episode's outcome in slot order (eq. 6.2 per episode)")
    stop_step: str = option("recorded", choices=("recorded", "dropped"),
                            doc="Alice's STOP decision: a step of her trajectory carrying her reward (recorded), or "
                                "not recorded, her reward on her last move (dropped; Algorithm 2)")


def check(cfg, source: str) -> None:
    """ASP's cross-checks: the demonstration buffer, several Alices and PPO's minibatches against the rest."""
    o, ppo_cfg, B = cfg.curriculum.options, cfg.ppo, cfg.train.num_envs
    sec = f"curriculum.{cfg.curriculum.name}"  # asp, or a variant's section holding ASP's options
    if o.demo_buffer and (o.behaviour_cloning or o.demo_batch >= cfg.td3.batch_size):
        raise ConfigError(f"{source}: {sec}.demo_buffer = true needs behaviour_cloning false (got "
                          f"{o.behaviour_cloning}) and demo_batch < td3.batch_size (got {o.demo_batch} >= "
                          f"{cfg.td3.batch_size})")
    if o.demo_buffer and cfg.td3.n_step > 1:
        raise ConfigError(f"{source}: {sec}.demo_buffer = true holds single transitions, so td3.n_step must be 1 "
                          f"(got {cfg.td3.n_step})")
    if o.alices == "svpg" and (o.num_alices < 2 or B % o.num_alices or o.alice_updates != "iteration"
                               or (B // o.num_alices * ppo_cfg.max_steps) % ppo_cfg.num_minibatches):
        raise ConfigError(
            f"{source}: {sec}.alices = 'svpg' needs num_alices >= 2 dividing train.num_envs (got "
            f"{o.num_alices} and {B}), alice_updates 'iteration' (got {o.alice_updates!r}) and ppo.num_minibatches "
            f"({ppo_cfg.num_minibatches}) dividing each Alice's padded steps (num_envs / num_alices x ppo.max_steps)")
    if cfg.td3.bc_coef > 0 and not o.demo_buffer:
        raise ConfigError(f"{source}: td3.bc_coef = {cfg.td3.bc_coef}: the imitation loss needs "
                          f"{sec}.demo_buffer = true")
    if o.alice_updates == "episode" and ppo_cfg.max_steps % ppo_cfg.num_minibatches:
        raise ConfigError(
            f"{source}: ppo.num_minibatches = {ppo_cfg.num_minibatches}: must divide ppo.max_steps "
            f"({ppo_cfg.max_steps}), the padded steps of one episode's update ({sec}.alice_updates: episode)")
    if (B * ppo_cfg.max_steps) % ppo_cfg.num_minibatches:
        raise ConfigError(
            f"{source}: ppo.num_minibatches = {ppo_cfg.num_minibatches}: must divide train.num_envs x "
            f"ppo.max_steps ({B * ppo_cfg.max_steps}), the padded steps of Alice's update")


@struct.dataclass
class ASPState:
    alices: Any  # ppo.PPOState with a leading [num_alices] axis
    window: jax.Array  # [B] int32, Alice's time limit per slot (dynamic windowing)
    env_steps: jax.Array  # int32, Alice's env steps so far
    iteration: jax.Array  # int32, iterations learnt from (whose turn it is, which episodes get random goals)
    demo: Any = None  # replay.ReplayState of Alice's relabelled trajectories (curriculum.asp.demo_buffer), else None


def stop_rule(cur) -> dict:
    """``alice_episode``'s STOP arguments from ASP's options: STOP only with the time rewards, by the action
    norm or, with ``stop: head``, by her extra output."""
    return {"use_stop": cur.alice_reward in ("time", "time_bounded"), "stop_threshold": cur.stop_threshold,
            "stop_head": cur.stop_head_at if cur.stop == "head" else None}


def slot_owners(B: int, num_alices: int) -> jax.Array:
    """``curriculum.asp.alices: svpg``: slot i is played by Alice i // (B / num_alices)."""
    return jnp.arange(B) // (B // num_alices)


class ASP(Teacher):
    """Alice (PPO, ``alice_spec``: input s || s0, Bob's actions plus the STOP head where chosen)."""

    name = "asp"
    options = ASPConfig
    check = staticmethod(check)
    moved = {f: f for f in ASPConfig.__dataclass_fields__}  # flat curriculum keys before issue 38
    columns = ("alice_ep_len", "alice_reward", "alice_window", "ppo_loss", "ppo_value_loss", "ppo_entropy")
    int_columns = ("alice_env_steps",)

    def __init__(self, cfg, env, bob_spec):
        super().__init__(cfg, env, bob_spec)
        cur = self.opts
        self.alice_spec = ppo.from_config(cfg.ppo, 2 * env.obs_dim, env.action_dim + (cur.stop == "head"))
        self.extra_rows = cur.demo_batch if cur.demo_buffer else 0

    def init(self, key: jax.Array) -> ASPState:
        """``num_alices`` PPO states, stacked on a leading axis; windows at Alice's time limit."""
        cur = self.opts
        alices = jax.vmap(lambda k: ppo.init(self.alice_spec, k))(jax.random.split(key, cur.num_alices))
        demo = replay.init(cur.demo_buffer_size, bob_example(self.env), check=False) if cur.demo_buffer else None
        return ASPState(alices=alices, window=jnp.full((self.num_envs,), self.cfg.ppo.max_steps, jnp.int32),
                        env_steps=jnp.zeros((), jnp.int32), iteration=jnp.zeros((), jnp.int32), demo=demo)

    def initial_states(self, key: jax.Array) -> jax.Array | None:
        if self.opts.random_init:  # ASP episodes from random initial states
            return jax.vmap(self.env.sample_init)(jax.random.split(key, self.num_envs))
        return None

    def propose(self, state, bob, buffer, inits, random_goals, reset_keys, key):
        """Algorithm 2 in every slot from the slot's s0; returns Alice's goals (random ones where due)."""
        cfg, env, B = self.cfg, self.env, self.num_envs
        cur = self.opts
        s0 = jax.vmap(lambda k, q: env.reset(k, init=q, goal=jnp.zeros(env.goal_dim)))(reset_keys, inits)
        window = state.window if cur.dynamic_window else jnp.full((B,), cfg.ppo.max_steps, jnp.int32)
        play = lambda act, s, w, k: alice_episode(env, act, s, cfg.ppo.max_steps, w, key=k, **stop_rule(cur))
        keys = jax.random.split(key, B)
        iteration = state.iteration
        play_each = lambda per_slot: jax.vmap(
            lambda a, s, w, k: play(lambda o, kk: ppo.act(self.alice_spec, a, o, kk), s, w, k)
        )(per_slot, s0, window, keys)
        others = None
        if cur.alices == "svpg":  # every Alice plays her slots
            alice_id = alice = None
            traj_a, t_a, g_alice = play_each(jax.tree.map(lambda x: x[slot_owners(B, cur.num_alices)], state.alices))
        else:  # Alice iteration mod num_alices plays every slot
            alice_id = iteration % cur.num_alices
            alice = jax.tree.map(lambda x: x[alice_id], state.alices)
            others = self.slot_alices(state, alice, jax.random.fold_in(key, 1))  # a subclass's other Alices
            if others is None:
                act_a = lambda o, k: ppo.act(self.alice_spec, alice, o, k)
                traj_a, t_a, g_alice = jax.vmap(lambda s, w, k: play(act_a, s, w, k))(s0, window, keys)
            else:
                traj_a, t_a, g_alice = play_each(others[0])
        episode = iteration * B + jnp.arange(B) + 1  # per seed, from 1
        if cur.random_goal_every > 0:
            from_alice = episode % cur.random_goal_every != 0
        else:
            from_alice = jnp.ones((B,), bool)
        goals = jnp.where(from_alice[:, None], g_alice, random_goals)
        if others is not None:  # another Alice's goals train Bob, and her trajectory is not this Alice's
            from_alice = from_alice & ~others[1]
        opponent = self.opponent(state, bob, inits, reset_keys, goals, jax.random.fold_in(key, 2))
        return goals, from_alice, (alice_id, alice, traj_a, t_a, goals, opponent)

    def learn(self, state, record, from_alice, bob, buffer, key):
        """Alice's reward and PPO update, the dynamic windows and behavioural cloning into Bob's ``buffer``."""
        cfg, env = self.cfg, self.env
        cur = self.opts
        alice_id, alice, traj_a, t_a, goals, opponent = record
        r_a = alice_reward(cur.alice_reward, t_a, *self.opponent_outcome(opponent, bob))
        # Algorithm 2 stops before recording the STOP decision (stop_step: dropped): her reward on her last move
        steps = traj_a.moved if cur.stop_step == "dropped" else traj_a.mask
        mask_a = steps & from_alice[:, None]
        rewards, terminal = last_step_rewards(mask_a, r_a)
        bonus = self.bonus(state, traj_a, mask_a)  # a subclass's per-step bonus (curricula.asp_curious)
        if bonus is not None:
            rewards = rewards + bonus
        batch = ppo.Rollout(
            obs=traj_a.obs, action=traj_a.action, log_prob=traj_a.log_prob, value=traj_a.value,
            reward=rewards, terminal=terminal, mask=mask_a, bootstrap_value=jnp.zeros(mask_a.shape, jnp.float32),
        )
        if cur.alices == "svpg":  # slots are contiguous per Alice: [B, T] -> [num_alices, B / num_alices, T]
            split = jax.tree.map(lambda x: x.reshape(cur.num_alices, -1, *x.shape[1:]), batch)
            alices, m_ppo = ppo.update_svpg(self.alice_spec, state.alices, split, key, cur.svpg_temperature)
        else:
            if cur.alice_updates == "episode":
                new_alice, m_ppo = update_per_episode(self.alice_spec, alice, batch, from_alice, key)
            else:
                new_alice, m_ppo = ppo.update(self.alice_spec, alice, batch, key)
            alices = jax.tree.map(lambda all_, one: all_.at[alice_id].set(one), state.alices, new_alice)
        window = state.window
        if cur.dynamic_window and cur.window_per == "seed":  # every slot shares the seed's window
            w = update_seed_window(state.window[0], bob.success, from_alice, cfg.ppo.max_steps)
            window = jnp.full_like(state.window, w)
        elif cur.dynamic_window:
            window = jnp.where(from_alice, update_window(state.window, bob.success, cfg.ppo.max_steps), state.window)
        metrics, demo = {}, state.demo
        if cur.behaviour_cloning or cur.demo_buffer:  # into Bob's replay (BC) or his demonstration buffer
            bc = jax.vmap(lambda tr, g: relabel_for_bc(env, tr, g))(traj_a, goals)
            bc_mask = bc.pop("mask") & (from_alice & ~bob.success)[:, None]
            if cur.demo_buffer:
                demo = replay.add_trajectories(demo, bc, bc_mask)
            else:
                buffer = replay.add_trajectories(buffer, bc, bc_mask)
            metrics["bc_transitions"] = jnp.sum(bc_mask)
        alice_steps = jnp.sum(jnp.where(from_alice, t_a, 0))
        n_alice = jnp.maximum(jnp.sum(from_alice), 1)
        metrics |= {
            "alice_ep_len": alice_steps / n_alice,
            "alice_reward": jnp.sum(jnp.where(from_alice, r_a, 0.0)) / n_alice,
            "alice_window": jnp.mean(window.astype(jnp.float32)),
            "ppo_loss": m_ppo["pg_loss"], "ppo_value_loss": m_ppo["v_loss"], "ppo_entropy": m_ppo["entropy"],
        }
        state = state.replace(alices=alices, window=window, env_steps=state.env_steps + alice_steps,
                              iteration=state.iteration + 1, demo=demo)
        return state, buffer, metrics

    # -- hooks of ASP's variants (curricula.asp_past, asp_curious), inert here -------------------------
    def slot_alices(self, state, alice, key: jax.Array):
        """(per-slot PPO states [B], [B] slots not played by the current Alice) or None: every slot is hers."""
        return None

    def opponent(self, state, bob, inits, reset_keys, goals: jax.Array, key: jax.Array):
        """What ``opponent_outcome`` needs besides Bob's own episode (None here); Bob's episodes start from
        ``env.reset(reset_key, init, goal)`` of the slot."""
        return None

    def opponent_outcome(self, opponent, bob) -> tuple[jax.Array, jax.Array]:
        """(t_B [B], Bob's success [B]) of Alice's reward (§6.3): Bob's own episode here."""
        return bob.length, bob.success

    def bonus(self, state, traj: AliceTrajectory, mask: jax.Array) -> jax.Array | None:
        """Rewards [B, T] added to Alice's ``(0, ..., 0, r_A)`` on her steps ``mask``; none in ASP."""
        return None

    def extra(self, state, buffer, key: jax.Array) -> dict | None:
        """``demo_batch`` rows of the demonstration buffer, flagged ``demo`` (rows of Bob's replay, unflagged,
        while it is empty)."""
        if not self.opts.demo_buffer:
            return None
        m = self.extra_rows
        k_demo, k_fill = jax.random.split(key)
        has = state.demo.size > 0
        rows = jax.tree.map(lambda a, b: jnp.where(has, a, b), replay.sample(state.demo, k_demo, m),
                            replay.sample(buffer, k_fill, m))
        return rows | {"demo": jnp.broadcast_to(has, (m,))}

    # -- the host's hooks -----------------------------------------------------------------------------
    def counters(self, state) -> dict:
        return {"alice_env_steps": state.env_steps}

    def env_steps(self, state) -> jax.Array:
        return state.env_steps

    def side_buffer_bytes(self) -> int:
        cur = self.opts
        return replay.memory_bytes(cur.demo_buffer_size, bob_example(self.env)) if cur.demo_buffer else 0

    def with_hyper(self, state, values: dict):
        """A sweep's per-seed ``ppo.ent_coef`` [S] into every Alice ([S, num_alices])."""
        if "ppo.ent_coef" not in values:
            return state
        hyper = state.alices.hyper
        ent = jnp.broadcast_to(values["ppo.ent_coef"][:, None], hyper.ent_coef.shape)
        return state.replace(alices=state.alices.replace(hyper=hyper.replace(ent_coef=ent)))

    def show(self, state, home: jax.Array, key: jax.Array):
        """Alice 0 (stochastic, as in training) proposing from ``home`` with her full time limit."""
        env, T = self.env, self.cfg.ppo.max_steps
        alice = jax.tree.map(lambda x: x[0], state.alices)
        s0 = env.reset(key, init=home, goal=jnp.zeros(env.goal_dim))
        act = lambda o, k: ppo.act(self.alice_spec, alice, o, k)
        traj, _, goal = alice_episode(env, act, s0, T, jnp.int32(T), key=key, **stop_rule(self.opts))
        return goal, traj.env_next_obs, traj.moved

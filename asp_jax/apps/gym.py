"""Gymnasium ``GoalEnv``s of the asp_jax tasks, for Stable-Baselines3 and other Gymnasium tooling.

- :class:`UR3eReachEnv`: the UR3e task of :mod:`asp_jax.envs.ur3e` stepped with MuJoCo's C API
  (``mujoco.MjModel``/``MjData`` on the same ``models/ur3e.xml``, ``N_FRAMES`` = 10 ``mj_step`` per
  decision). Everything task-related (joint ranges, action scaling, observation layout, goal samplers,
  rewards, success radius) comes from :mod:`asp_jax.envs.ur3e.task`, which the MJX env uses too, so the
  two cannot drift apart. ``tests/test_gym.py`` checks that both give the same trajectory (MuJoCo C
  computes in float64, MJX in float32; the measured gap and the tolerance are stated there).
- :class:`PointMassEnv`: the point mass of :mod:`asp_jax.envs.pointmass` in numpy (N = 1 or 2).
- :class:`PointMazeEnv`: the U-maze of :mod:`asp_jax.envs.maze`, on the same task definition
  (:mod:`asp_jax.envs.maze_task`: walls, moves, goal sampling, the fixed evaluation goals).

GoalEnv API (as ``gymnasium_robotics.core.GoalEnv``; Gymnasium 1.x no longer ships that class):
dict observation ``observation`` / ``achieved_goal`` / ``desired_goal``; ``compute_reward(achieved,
desired, info)`` vectorised over leading axes (what HER relabelling calls); ``compute_terminated`` /
``compute_truncated``; ``reset(seed=..., options={"init": ..., "goal": ...})`` where ``init`` is
``"home"``, ``"random"`` or the init vector (the 5 controlled joint angles; the point mass position) and
``goal`` a point of the goal space. ``terminated`` is True on success (or a NaN, see below); time limits
are truncations added by ``gymnasium.make`` (``max_episode_steps`` of the registration).

Bad input, as in the JAX envs: an action of the wrong shape raises ``ValueError``; non-finite entries
become 0 (NaN) or the nearest bound (inf), the step gets reward 0 and ends the episode with
``info["nan"] = True``; physics that turns non-finite is rolled back to the last finite state and also
ends the episode. ``info["is_success"]`` is never True on such a step.

Registered ids (``import asp_jax.apps.gym``): ``asp_jax/UR3eReach-v0`` (sparse), ``asp_jax/UR3eReachDense-v0``,
``asp_jax/UR3eReachRandomInit-v0`` (sparse, random initial joint angles), ``asp_jax/UR3eNearBase-v0``
(sparse, uniform goals, the near-base task of issue 40 (b): ``evaluation_goals``, ``info["hard_goal"]``),
``asp_jax/UR3eBox-v0`` (the same with the open box of issue 40 (a): a wall touched ends the episode,
``info["collision"]``),
``asp_jax/PointMass1D-v0``, ``asp_jax/PointMass2D-v0``, ``asp_jax/PointMaze-v0``. UR3e episodes last at
most 150 decisions (15 s; the thesis's Bob limit is 150 or 200, Table 7.1), point mass episodes 100, maze
episodes 200.
"""

from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
from gymnasium import spaces

from asp_jax.envs import maze_task
from asp_jax.envs.ur3e import task

UR3E_MAX_EPISODE_STEPS = 150
POINTMASS_MAX_EPISODE_STEPS = 100
MAZE_MAX_EPISODE_STEPS = 200
POINTMASS_BOUND = 1.5  # as asp_jax.envs.pointmass (not imported: that module pulls in brax)
POINTMASS_MAX_ACTION = 0.05


class GoalEnv(gymnasium.Env):
    """Gymnasium-Robotics' ``GoalEnv`` interface: a dict observation with the goal keys and a
    vectorised ``compute_reward`` (HER calls it on relabelled goals)."""

    GOAL_KEYS = ("observation", "achieved_goal", "desired_goal")

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if not isinstance(self.observation_space, spaces.Dict) or set(self.observation_space.spaces) != set(
            self.GOAL_KEYS
        ):
            raise gymnasium.error.Error(f"GoalEnv needs a Dict observation space with keys {self.GOAL_KEYS}")

    def _reset_options(self, seed: int | None, options: dict | None) -> tuple:
        """``reset``'s start: seeds the env, refuses unknown options; (init, goal) with the env's ``init``."""
        GoalEnv.reset(self, seed=seed)
        options = dict(options or {})
        unknown = set(options) - {"init", "goal"}
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; allowed: 'init', 'goal'")
        return options.get("init", self.init), options.get("goal")

    def compute_reward(self, achieved_goal, desired_goal, info) -> np.ndarray:
        raise NotImplementedError

    def compute_terminated(self, achieved_goal, desired_goal, info) -> np.ndarray:
        raise NotImplementedError

    def compute_truncated(self, achieved_goal, desired_goal, info) -> np.ndarray:
        """Time limits come from ``gymnasium.make`` (TimeLimit), never from the task."""
        return np.zeros(np.shape(achieved_goal)[:-1], bool)


def _box(dim: int, low=-np.inf, high=np.inf) -> spaces.Box:
    return spaces.Box(low, high, shape=(dim,), dtype=np.float32)


def _check_action(action, dim: int) -> tuple[np.ndarray, bool]:
    a = np.asarray(action, np.float32)
    if a.shape != (dim,):
        raise ValueError(f"action must have shape ({dim},), got {a.shape}")
    return a, bool(not np.all(np.isfinite(a)))


def _vector_option(value, dim: int, name: str) -> np.ndarray:
    v = np.asarray(value, np.float32)
    if v.shape != (dim,):
        raise ValueError(f"options[{name!r}] must have shape ({dim},), got {v.shape}")
    return v


class UR3eReachEnv(GoalEnv):
    """UR3e reaching (SPEC §1a) on MuJoCo C. Observation (eq. 4.1, float32): 6 joint angles, 6 joint
    velocities, gripper closure, EE xyz; goals are EE positions; actions [-1, 1]^5 = ±3° target changes of
    base/shoulder/elbow/wrist1/wrist2."""

    metadata = {"render_modes": []}

    def __init__(self, reward: str = "sparse", init: str = "home", goal_sampler: str = "spherical",
                 success_radius: float = task.SUCCESS_RADIUS, model_path: str | None = None,
                 hard_region: str = "none"):
        task.validate_options(reward, init, goal_sampler, success_radius, hard_region)
        self.reward_type, self.init, self.goal_sampler = reward, init, goal_sampler
        self.hard_region = hard_region
        self.success_radius = float(success_radius)
        self.model = mujoco.MjModel.from_xml_path(str(model_path or task.model_path()))
        if abs(self.model.opt.timestep - task.TIMESTEP) > 1e-12:
            raise ValueError(f"ur3e model timestep {self.model.opt.timestep} != {task.TIMESTEP}")
        m = self.model
        qadr = [int(m.jnt_qposadr[m.joint(n).id]) for n in task.JOINT_NAMES]
        if qadr != list(range(6)) or m.nu != m.nq or m.nv != m.nq:
            raise ValueError("ur3e model: the 6 arm joints must come first and each joint have one actuator")
        self._fadr = np.array([int(m.jnt_qposadr[m.joint(n).id]) for n in task.FINGER_JOINTS])
        self._ee = m.site(task.EE_SITE).id
        self._chain = ([m.body(n).id for n in task.CHAIN_BODIES], [m.site(n).id for n in task.CHAIN_SITES])
        self.data = mujoco.MjData(m)
        self._goal = np.zeros(task.GOAL_DIM, np.float32)
        self._obs = np.zeros(task.OBS_DIM, np.float32)
        self.action_space = _box(task.ACTION_DIM, -1.0, 1.0)
        self.observation_space = spaces.Dict(
            {"observation": _box(task.OBS_DIM), "achieved_goal": _box(task.GOAL_DIM),
             "desired_goal": _box(task.GOAL_DIM)}
        )

    # -- Gymnasium API ------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        init, goal = self._reset_options(seed, options)
        if isinstance(init, str):
            if init not in task.INITS:
                raise ValueError(f"options['init'] must be one of {task.INITS} or a ({task.INIT_DIM},) vector")
            init = self.sample_init() if init == "random" else task.HOME
        init = _vector_option(init, task.INIT_DIM, "init")
        # Non-finite entries go to home, the rest is clipped to the ranges (as the MJX env does).
        init = task.clip_init(np.where(np.isfinite(init), init, 0.0)).astype(np.float32)
        self._goal = self.sample_goal() if goal is None else _vector_option(goal, task.GOAL_DIM, "goal")
        d = self.data
        mujoco.mj_resetData(self.model, d)
        # float32 values, as the MJX env starts from; the physics then runs in float64.
        d.qpos[:5] = init
        d.ctrl[:] = d.qpos
        mujoco.mj_forward(self.model, d)
        self._obs = self._observe()
        self._last_chain = self._chain_points()
        return self._dict_obs(), self._info(False, False)

    def step(self, action):
        action, bad = _check_action(action, task.ACTION_DIM)
        m, d = self.model, self.data
        q0, v0, ctrl0, time0 = d.qpos.copy(), d.qvel.copy(), d.ctrl.copy(), d.time
        d.ctrl[:5] = task.next_target(d.qpos[:5].astype(np.float32), action)
        mujoco.mj_step(m, d, nstep=task.N_FRAMES)
        obs = self._observe()
        diverged = not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel)) and np.all(np.isfinite(obs)))
        if diverged:  # keep the last finite state: nothing non-finite leaves this function
            d.qpos[:], d.qvel[:], d.ctrl[:], d.time = q0, v0, ctrl0, time0
            mujoco.mj_forward(m, d)
        else:
            self._obs = obs
        nan = bad or diverged
        chain0, self._last_chain = self._last_chain, self._chain_points()
        collision = self._collides(chain0, self._last_chain)
        achieved = self._obs[task.OBS_EE]
        success = bool(task.is_success(achieved, self._goal, self.success_radius)) and not nan and not collision
        reward = 0.0 if nan else float(self.compute_reward(achieved, self._goal, None))
        if collision and self.reward_type == "sparse":
            reward = 0.0
        return self._dict_obs(), reward, success or nan or collision, False, self._info(success, nan, collision)

    # -- GoalEnv ------------------------------------------------------------------------------------
    def compute_reward(self, achieved_goal, desired_goal, info) -> np.ndarray:
        r = task.compute_reward(np.asarray(achieved_goal, np.float32), np.asarray(desired_goal, np.float32),
                                self.reward_type, self.success_radius)
        return np.asarray(r, np.float32)

    def compute_terminated(self, achieved_goal, desired_goal, info) -> np.ndarray:
        return np.asarray(task.is_success(np.asarray(achieved_goal), np.asarray(desired_goal), self.success_radius))

    # -- goal-env protocol (as the JAX envs) --------------------------------------------------------
    def sample_goal(self) -> np.ndarray:
        u = self.np_random.random(task.GOAL_DIM)
        return np.asarray(task.sample_goal_from_unit(u, self.goal_sampler), np.float32)

    def sample_init(self) -> np.ndarray:
        return np.asarray(task.init_from_unit(self.np_random.random(task.INIT_DIM)), np.float32)

    @property
    def goal(self) -> np.ndarray:
        return self._goal.copy()

    def evaluation_goals(self, n: int) -> np.ndarray | None:
        """The near-base task's fixed evaluation goals (as the MJX env's), or None without a hard region."""
        return None if self.hard_region == "none" else task.evaluation_goals(n, self.hard_region)

    # -- internals ----------------------------------------------------------------------------------
    def _observe(self) -> np.ndarray:
        d = self.data
        gripper = task.gripper_closure(d.qpos[self._fadr])
        return task.make_obs(d.qpos[:6], d.qvel[:6], gripper, d.site_xpos[self._ee]).astype(np.float32)

    def _dict_obs(self) -> dict:
        return {"observation": self._obs.copy(), "achieved_goal": self._obs[task.OBS_EE].copy(),
                "desired_goal": self._goal.copy()}

    def _chain_points(self) -> np.ndarray:
        return np.concatenate([self.data.xpos[self._chain[0]], self.data.site_xpos[self._chain[1]]]).astype(
            np.float32)

    def _collides(self, chain0: np.ndarray, chain1: np.ndarray) -> bool:
        """The box task's check (as the MJX env's): a link's capsule touches a wall of the box, at the end of
        the step or halfway."""
        if self.hard_region != "box":
            return False
        return bool(np.any(task.links_hit_walls(task.swept_chain(chain0, chain1))))

    def _info(self, success: bool, nan: bool, collision: bool = False) -> dict:
        dist = float(task.distance(self._obs[task.OBS_EE], self._goal))
        info = {"is_success": bool(success), "nan": bool(nan), "distance": dist, "collision": bool(collision)}
        if self.hard_region != "none":
            info["hard_goal"] = bool(task.is_hard(self._goal, self.hard_region))
        return info


class PointMassEnv(GoalEnv):
    """Point mass in N = 1 or 2 dimensions (SPEC §1b), numpy: s' = clip(s + 0.05 a, ±1.5), goal reached
    within ``success_radius`` (terminates), reward 1 if reached else 0, goals uniform over the state space."""

    metadata = {"render_modes": []}

    def __init__(self, dim: int = 2, init: str = "home", success_radius: float = 0.05):
        if dim not in (1, 2):
            raise ValueError(f"pointmass dim must be 1 or 2, got {dim}")
        if init not in ("home", "origin", "random"):
            raise ValueError(f"pointmass init must be 'home' (origin) or 'random', got {init!r}")
        if not success_radius > 0:
            raise ValueError(f"pointmass success_radius must be > 0, got {success_radius!r}")
        self.dim, self.init, self.success_radius = dim, "home" if init == "origin" else init, float(success_radius)
        self._pos = np.zeros(dim, np.float32)
        self._goal = np.zeros(dim, np.float32)
        self.action_space = _box(dim, -1.0, 1.0)
        b = POINTMASS_BOUND
        self.observation_space = spaces.Dict(
            {"observation": _box(dim, -b, b), "achieved_goal": _box(dim, -b, b), "desired_goal": _box(dim, -b, b)}
        )

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        init, goal = self._reset_options(seed, options)
        if isinstance(init, str):
            if init not in ("home", "origin", "random"):
                raise ValueError(f"options['init'] must be 'home', 'random' or a ({self.dim},) vector")
            init = self._sample() if init == "random" else self._home()
        self._pos = self._start(_vector_option(init, self.dim, "init")).astype(np.float32)
        self._goal = self._sample() if goal is None else _vector_option(goal, self.dim, "goal")
        return self._dict_obs(), self._info(False, False)

    def step(self, action):
        action, nan = _check_action(action, self.dim)
        self._pos = self._move(self._pos, np.asarray(action, np.float32)).astype(np.float32)
        success = bool(self.compute_terminated(self._pos, self._goal, None)) and not nan
        reward = 0.0 if nan else float(self.compute_reward(self._pos, self._goal, None))
        return self._dict_obs(), reward, success or nan, False, self._info(success, nan)

    def compute_reward(self, achieved_goal, desired_goal, info) -> np.ndarray:
        return self.compute_terminated(achieved_goal, desired_goal, info).astype(np.float32)

    def compute_terminated(self, achieved_goal, desired_goal, info) -> np.ndarray:
        a, g = np.asarray(achieved_goal, np.float32), np.asarray(desired_goal, np.float32)
        return np.linalg.norm(a - g, axis=-1) < self.success_radius

    # -- the task's hooks (the maze overrides them) ---------------------------------------------------
    def _move(self, pos: np.ndarray, action: np.ndarray) -> np.ndarray:
        action = np.clip(np.nan_to_num(action, nan=0.0, posinf=1.0, neginf=-1.0), -1.0, 1.0)
        return np.clip(pos + np.float32(POINTMASS_MAX_ACTION) * action, -POINTMASS_BOUND, POINTMASS_BOUND)

    def _sample(self) -> np.ndarray:
        """A goal or random initial state: uniform over the state space."""
        return self.np_random.uniform(-POINTMASS_BOUND, POINTMASS_BOUND, self.dim).astype(np.float32)

    def _home(self) -> np.ndarray:
        return np.zeros(self.dim, np.float32)

    def _start(self, init: np.ndarray) -> np.ndarray:
        """A given initial state as the JAX env takes it: non-finite entries 0, clipped to the bounds."""
        return np.clip(np.where(np.isfinite(init), init, 0.0), -POINTMASS_BOUND, POINTMASS_BOUND)

    def _dict_obs(self) -> dict:
        return {"observation": self._pos.copy(), "achieved_goal": self._pos.copy(), "desired_goal": self._goal.copy()}

    def _info(self, success: bool, nan: bool) -> dict:
        return {"is_success": bool(success), "nan": bool(nan),
                "distance": float(np.linalg.norm(self._pos - self._goal))}


class PointMazeEnv(PointMassEnv):
    """The point-mass U-maze (``asp_jax.envs.maze``) in numpy: the point mass's step with ``maze_task.move``,
    goals and random initial states uniform over the free area, home at ``maze_task.HOME``."""

    def __init__(self, init: str = "home", success_radius: float = maze_task.SUCCESS_RADIUS):
        if init not in ("home", "random"):
            raise ValueError(f"maze init must be 'home' or 'random', got {init!r}")
        if not success_radius > 0:
            raise ValueError(f"maze success_radius must be > 0, got {success_radius!r}")
        super().__init__(dim=2, init=init, success_radius=success_radius)
        self._pos, self._goal = maze_task.HOME.copy(), maze_task.HOME.copy()
        b = maze_task.BOUND
        self.observation_space = spaces.Dict(
            {"observation": _box(2, -b, b), "achieved_goal": _box(2, -b, b), "desired_goal": _box(2, -b, b)})

    def compute_terminated(self, achieved_goal, desired_goal, info) -> np.ndarray:
        return maze_task.is_success(np.asarray(achieved_goal, np.float32), np.asarray(desired_goal, np.float32),
                                    self.success_radius)

    def _move(self, pos: np.ndarray, action: np.ndarray) -> np.ndarray:
        return maze_task.move(pos, action)

    def _sample(self) -> np.ndarray:
        return maze_task.from_unit(self.np_random.random(3))

    def _home(self) -> np.ndarray:
        return maze_task.HOME.copy()

    def _start(self, init: np.ndarray) -> np.ndarray:
        return init  # as the JAX maze env: a given initial state is taken as it is

    def _info(self, success: bool, nan: bool) -> dict:
        return super()._info(success, nan) | {"hard_goal": bool(maze_task.is_hard(self._goal))}


ENV_IDS = {
    "asp_jax/UR3eReach-v0": ("asp_jax.apps.gym:UR3eReachEnv", {"reward": "sparse"}, UR3E_MAX_EPISODE_STEPS),
    "asp_jax/UR3eReachDense-v0": ("asp_jax.apps.gym:UR3eReachEnv", {"reward": "dense"}, UR3E_MAX_EPISODE_STEPS),
    "asp_jax/UR3eReachRandomInit-v0": ("asp_jax.apps.gym:UR3eReachEnv", {"reward": "sparse", "init": "random"},
                                       UR3E_MAX_EPISODE_STEPS),
    "asp_jax/UR3eNearBase-v0": ("asp_jax.apps.gym:UR3eReachEnv",
                                {"reward": "sparse", "goal_sampler": "uniform", "hard_region": "near_base"},
                                UR3E_MAX_EPISODE_STEPS),
    "asp_jax/UR3eBox-v0": ("asp_jax.apps.gym:UR3eReachEnv",
                           {"reward": "sparse", "goal_sampler": "uniform", "hard_region": "box"},
                           UR3E_MAX_EPISODE_STEPS),
    "asp_jax/PointMass1D-v0": ("asp_jax.apps.gym:PointMassEnv", {"dim": 1}, POINTMASS_MAX_EPISODE_STEPS),
    "asp_jax/PointMass2D-v0": ("asp_jax.apps.gym:PointMassEnv", {"dim": 2}, POINTMASS_MAX_EPISODE_STEPS),
    "asp_jax/PointMaze-v0": ("asp_jax.apps.gym:PointMazeEnv", {}, MAZE_MAX_EPISODE_STEPS),
}


def register_envs() -> None:
    """Registers :data:`ENV_IDS` with Gymnasium (idempotent)."""
    for env_id, (entry, kwargs, steps) in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point=entry, kwargs=kwargs, max_episode_steps=steps)


register_envs()

__all__ = ["ENV_IDS", "GoalEnv", "PointMassEnv", "PointMazeEnv", "UR3eReachEnv", "register_envs"]


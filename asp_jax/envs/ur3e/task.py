"""The UR3e motion-planning task, independent of the simulator (thesis §4.1.3, SPEC §1a).

One definition shared by the MJX env (``asp_jax.envs.ur3e.env``) and the MuJoCo-C/Gymnasium env
(``asp_jax.apps.gym``), so the two cannot drift apart: joint ranges (Table 4.1), action scaling (eq. 4.2, ±3°
per decision), the 16-D observation layout (eq. 4.1), the goal samplers (eq. 4.3 and uniform-in-volume)
and the rewards (eq. 4.5, with its sign fixed). Every function works on numpy arrays and on jax arrays
(also under ``jit``/``vmap``): it picks ``numpy`` or ``jax.numpy`` from its inputs. Samplers take
uniform variates ``u in [0, 1)^k`` rather than a key or a generator, so each simulator draws them its own
way.

Frames (see ``models/ur3e.xml``): z up, the table is z = 0 through the base, the front of the robot is
the +y half-space. Home (all joints 0) is the arm pointing straight up.
"""

from __future__ import annotations

import os
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

JOINT_NAMES = ("base_joint", "shoulder_joint", "elbow_joint", "wrist1_joint", "wrist2_joint", "wrist3_joint")
FINGER_JOINTS = ("left_finger_joint", "right_finger_joint")
EE_SITE = "ee"

# Table 4.1: degrees from home for the 5 controlled joints (wrist3 and the gripper are held).
JOINT_RANGES_DEG = np.array([[-90.0, 90.0], [0.0, 90.0], [0.0, 150.0], [-180.0, 180.0], [-180.0, 0.0]])
JOINT_LOW = np.deg2rad(JOINT_RANGES_DEG[:, 0]).astype(np.float32)
JOINT_HIGH = np.deg2rad(JOINT_RANGES_DEG[:, 1]).astype(np.float32)
HOME = np.zeros(5, np.float32)

ACTION_DIM = 5
INIT_DIM = 5  # an initial state is the 5 controlled joint angles (wrist3, gripper at home; zero velocity)
OBS_DIM = 16
GOAL_DIM = 3
MAX_DELTA = float(np.deg2rad(3.0))  # eq. 4.2: |delta| <= 3 deg = 0.0524 rad per decision (30 deg/s at 10 Hz)

TIMESTEP = 0.01  # 100 Hz physics (model option; checked by the tests)
N_FRAMES = 10  # physics steps per decision: 10 Hz control

# Observation layout, eq. 4.1: [theta (6), theta_dot (6), x_gripper, x_ee (3)].
OBS_QPOS = slice(0, 6)
OBS_QVEL = slice(6, 12)
OBS_GRIPPER = 12
OBS_EE = slice(13, 16)

# Gripper: two fingers of FINGER_STROKE each; x_gripper = closure in [0, 1] (0 open, 1 closed, thesis §3.2).
FINGER_STROKE = 0.025

# Goal space: quarter sphere of radius R_MIN..R_MAX around the base, y >= 0 (front), z >= 0 (above table).
R_MIN, R_MAX = 0.1, 0.7
SUCCESS_RADIUS = 0.05

GOAL_SAMPLERS = ("spherical", "uniform")
HARD_REGIONS = ("none", "near_base", "box")
REWARDS = ("dense", "sparse")
INITS = ("home", "random")


def _xp(*arrays):
    """``jax.numpy`` if any input is a jax array (tracers included), else ``numpy``."""
    return jnp if any(isinstance(a, jax.Array) for a in arrays) else np


# -- actions --------------------------------------------------------------------------------------
def scale_action(action):
    """Policy units [-1, 1]^5 -> target deltas in radians: the one place the action is scaled.

    Non-finite entries become 0 (NaN) or the nearest bound (±inf); out-of-range values are clipped."""
    xp = _xp(action)
    action = xp.clip(xp.nan_to_num(action, nan=0.0, posinf=1.0, neginf=-1.0), -1.0, 1.0)
    return MAX_DELTA * action


def next_target(q, action):
    """PD targets for the 5 controlled joints: current angle + scaled delta, clipped to Table 4.1."""
    xp = _xp(q, action)
    return xp.clip(q + scale_action(action), JOINT_LOW, JOINT_HIGH)


def clip_init(q):
    xp = _xp(q)
    return xp.clip(q, JOINT_LOW, JOINT_HIGH)


def init_from_unit(u):
    """``random`` init: uniform in the joint ranges, from ``u`` uniform in [0, 1)^5."""
    return JOINT_LOW + u * (JOINT_HIGH - JOINT_LOW)


# -- observation ----------------------------------------------------------------------------------
def gripper_closure(finger_q):
    """Relative gripper position from the two finger slides: 0 open, 1 closed."""
    xp = _xp(finger_q)
    return xp.sum(finger_q, axis=-1) / (2 * FINGER_STROKE)


def make_obs(qpos6, qvel6, gripper, ee):
    """eq. 4.1: [6 joint angles, 6 joint velocities, gripper, ee xyz] -> 16-D."""
    xp = _xp(qpos6, qvel6, gripper, ee)
    return xp.concatenate([qpos6, qvel6, xp.asarray(gripper, dtype=qpos6.dtype)[..., None], ee], axis=-1)


def achieved_from_obs(obs):
    return obs[..., OBS_EE]


# -- goals ----------------------------------------------------------------------------------------
def _to_cartesian(r, phi, theta, xp):
    """phi: azimuth from the front axis +y (towards +x); theta: polar angle from +z."""
    s = xp.sin(theta)
    return xp.stack([r * s * xp.sin(phi), r * s * xp.cos(phi), r * xp.cos(theta)], axis=-1)


def spherical_goal(u):
    """eq. 4.3 (the thesis's sampler): r ~ U(0.1, 0.7), phi ~ U(-pi/2, pi/2), theta ~ U(0, pi/2).

    Not uniform in volume (eq. 4.4): goals crowd near the base and the vertical axis."""
    xp = _xp(u)
    r = R_MIN + u[..., 0] * (R_MAX - R_MIN)
    phi = (u[..., 1] - 0.5) * np.pi
    theta = u[..., 2] * (np.pi / 2)
    return _to_cartesian(r, phi, theta, xp)


def uniform_goal(u):
    """Uniform in the volume of the quarter sphere shell: r^3 ~ U, cos(theta) ~ U, phi ~ U."""
    xp = _xp(u)
    r = (R_MIN**3 + u[..., 0] * (R_MAX**3 - R_MIN**3)) ** (1.0 / 3.0)
    phi = (u[..., 1] - 0.5) * np.pi
    theta = xp.arccos(1.0 - u[..., 2])  # cos(theta) uniform in (0, 1]
    return _to_cartesian(r, phi, theta, xp)


def sample_goal_from_unit(u, sampler: str):
    if sampler == "spherical":
        return spherical_goal(u)
    if sampler == "uniform":
        return uniform_goal(u)
    raise ValueError(f"ur3e goal_sampler must be one of {GOAL_SAMPLERS}, got {sampler!r}")


def in_goal_space(g, tol: float = 1e-6):
    """True where ``g`` lies in the quarter sphere shell (y >= 0, z >= 0, R_MIN <= |g| <= R_MAX)."""
    xp = _xp(g)
    r = xp.linalg.norm(g, axis=-1)
    return (r >= R_MIN - tol) & (r <= R_MAX + tol) & (g[..., 1] >= -tol) & (g[..., 2] >= -tol)


# -- hard regions (issue 40 (a), (b)) ---------------------------------------------------------------
# ``near_base`` (b): goals within NEAR_BASE_R = 0.30 m of the base (7.6 % of the goal volume), most of them
# below or beside the shoulder (at z = 0.15): the arm must fold, the elbow towards its 150 deg limit, far in
# joint space from home (the arm up, the end effector at (-0.37, 0, 0.69)). 1,000 random-action episodes of
# 200 steps from home came within 5 cm of none of them.
# ``box`` (a): an open box on the table in front of the robot (inner half-width BOX_HALF = 0.09 m around
# BOX_CENTER, walls BOX_WALL = 0.01 m thick and BOX_HEIGHT = 0.10 m high); the hard region is its inside.
# The arm must reach over a wall and down, the gripper near vertical: of 200,000 joint configurations drawn
# uniformly in the ranges, 0.03 % put the end effector inside with no link touching a wall. The links are
# capsules of radius LINK_RADIUS around the segments between CHAIN_BODIES' origins and CHAIN_SITES
# (``links_hit_walls``); a step that ends with one touching a wall ends the episode as a failure.
# In both, some goals at table height beyond the reach (rho = |(x, y)| >= 0.60 and z < 0.15, 8 % of the
# volume) are out of reach (none of 100,000 random joint configurations within 5 cm where r > 0.64), so the
# evaluation leaves that rim out.
NEAR_BASE_R = 0.30
BOX_CENTER = np.array([0.0, 0.40], np.float32)
BOX_HALF, BOX_WALL, BOX_HEIGHT = 0.09, 0.01, 0.10
BOX_CORE = 0.05  # the evaluation's box goals: within this of the centre (x, y), where the gripper fits
LINK_RADIUS = 0.04  # the upper arm's capsule; the forearm (0.033), wrist (0.03) and gripper (0.04) are thinner
CHAIN_BODIES = ("shoulder_link", "forearm_link", "wrist1_link", "wrist3_link")
CHAIN_SITES = ("flange", "ee")
RIM_RHO, RIM_Z = 0.60, 0.15
HARD_SHARE = 0.2  # of the evaluation goals
EVAL_SEED = 40  # the NumPy seed of the fixed evaluation goals


def box_walls() -> np.ndarray:
    """The box's 4 walls as axis-aligned boxes [4, 2 (lo, hi), 3]."""
    (cx, cy), h, t = BOX_CENTER, BOX_HALF, BOX_WALL
    out = []
    for side in (-1.0, 1.0):
        x0 = cx + h if side > 0 else cx - h - t
        out.append([[x0, cy - h - t, 0.0], [x0 + t, cy + h + t, BOX_HEIGHT]])  # the walls at x = cx +- h
        y0 = cy + h if side > 0 else cy - h - t
        out.append([[cx - h - t, y0, 0.0], [cx + h + t, y0 + t, BOX_HEIGHT]])  # the walls at y = cy +- h
    return np.asarray(out, np.float32)


def box_geoms_xml() -> str:
    """The box's walls as MJCF ``<geom>`` elements (no contacts: drawn only, e.g. in videos)."""
    out = []
    for lo, hi in box_walls():
        c, h = (lo + hi) / 2, (hi - lo) / 2
        out.append(f'<geom type="box" pos="{c[0]:.4f} {c[1]:.4f} {c[2]:.4f}" size="{h[0]:.4f} {h[1]:.4f} '
                   f'{h[2]:.4f}" rgba="0.55 0.4 0.25 1" contype="0" conaffinity="0"/>')
    return "\n".join(out)


def model_xml_with_box() -> str:
    """``models/ur3e.xml`` with the box's walls in its world body (for drawing the box task)."""
    xml = model_path().read_text()
    if "</worldbody>" not in xml:
        raise ValueError(f"{model_path()}: no </worldbody> to add the box to")
    return xml.replace("</worldbody>", box_geoms_xml() + "\n  </worldbody>", 1)


def in_box(g, half: float = BOX_HALF):
    """Goals [..., 3] inside the box (within ``half`` of its centre in x and y, below its walls' top)."""
    xp = _xp(g)
    c = xp.asarray(BOX_CENTER)
    return xp.all(xp.abs(g[..., :2] - c) < half, axis=-1) & (g[..., 2] > 0) & (g[..., 2] < BOX_HEIGHT)


def links_hit_walls(chain, samples: int = 8, radius: float = LINK_RADIUS):
    """True where a capsule of ``radius`` around a segment of ``chain`` [..., P, 3] (consecutive points of
    the arm: CHAIN_BODIES' origins, then CHAIN_SITES) touches one of the box's walls; each segment is
    checked at ``samples`` evenly spaced points (3.6 cm apart at most: the longest segment, forearm to
    wrist 1, is 0.25 m)."""
    xp = _xp(chain)
    t = xp.linspace(0.0, 1.0, samples)[:, None]
    a, b = chain[..., :-1, None, :], chain[..., 1:, None, :]
    pts = (a * (1 - t) + b * t).reshape(chain.shape[:-2] + (-1, 3))  # [..., (P-1) samples, 3]
    return xp.any(wall_distance(pts) < radius, axis=(-2, -1))


def wall_distance(points):
    """Distance of points [..., N, 3] to each of the box's walls [..., 4, N] (0 inside a wall)."""
    xp = _xp(points)
    walls = xp.asarray(box_walls())
    lo, hi = walls[:, None, 0], walls[:, None, 1]  # [4, 1, 3]
    gap = xp.maximum(xp.maximum(lo - points[..., None, :, :], 0.0), points[..., None, :, :] - hi)
    return xp.linalg.norm(gap, axis=-1)


def swept_chain(chain0, chain1):
    """The chains a step ``chain0 -> chain1`` [..., P, 3] is checked at: halfway (the points' linear midpoints,
    within 1.7 mm of the arm's at 3 deg per joint) and at its end, stacked [..., 2, P, 3]. A point moves at
    most 0.091 m per decision (5,000 random configurations, every joint +-3 deg), so between two checks at
    most 0.046 m: less than a capsule's diameter plus a wall (0.09 m), and nothing crosses a wall unseen."""
    xp = _xp(chain0, chain1)
    return xp.stack([(chain0 + chain1) / 2, chain1], axis=-3)


def is_hard(g, region: str = "near_base"):
    """The subspace label of goals [..., 3] (used by the evaluation's columns only): near the base, or
    inside the box."""
    xp = _xp(g)
    if region == "near_base":
        return xp.linalg.norm(g, axis=-1) < NEAR_BASE_R
    if region == "box":
        return in_box(g)
    raise ValueError(f"ur3e hard_region must be one of {HARD_REGIONS[1:]}, got {region!r}")


def _rim(g):
    return (np.linalg.norm(g[..., :2], axis=-1) >= RIM_RHO) & (g[..., 2] < RIM_Z)


def _evaluation_pool(g, region: str, hard: bool):
    """Which of the candidate goals ``g`` the evaluation may use as hard (``hard``) or other goals."""
    if region == "box":  # inside: the core where the gripper fits; outside: off the box and its walls
        if hard:
            return in_box(g, BOX_CORE)
        in_wall = np.any(wall_distance(g) == 0.0, axis=0)
        return ~in_box(g) & ~in_wall & ~_rim(g)
    return is_hard(g, region) if hard else ~is_hard(g, region) & ~_rim(g)


def evaluation_goals(n: int, region: str = "near_base") -> np.ndarray:
    """The fixed evaluation set [n, 3] of a task with a hard region: ``round(HARD_SHARE n)`` hard goals first
    (near the base; inside the box's core), then goals outside it and off the out-of-reach rim, each uniform
    in volume (``uniform_goal``, or for the box's inside uniform in its core, z in (0.01, 0.09)), drawn by
    rejection from ``EVAL_SEED``: the same goals for every seed, evaluation and run."""
    rng = np.random.default_rng(EVAL_SEED)
    n_hard = int(round(HARD_SHARE * n))
    parts = []
    for hard, count in ((True, n_hard), (False, n - n_hard)):
        picked = np.zeros((0, GOAL_DIM))
        while len(picked) < count:
            u = rng.random((256, GOAL_DIM))
            if region == "box" and hard:
                g = np.concatenate([BOX_CENTER + (2 * u[:, :2] - 1) * BOX_CORE, 0.01 + 0.08 * u[:, 2:]], -1)
            else:
                g = uniform_goal(u)
            picked = np.concatenate([picked, g[_evaluation_pool(g, region, hard)]])
        parts.append(picked[:count])
    return np.concatenate(parts).astype(np.float32)


# -- rewards --------------------------------------------------------------------------------------
def distance(achieved, desired):
    xp = _xp(achieved, desired)
    return xp.linalg.norm(achieved - desired, axis=-1)


def is_success(achieved, desired, radius: float = SUCCESS_RADIUS):
    return distance(achieved, desired) < radius


def compute_reward(achieved, desired, reward: str, radius: float = SUCCESS_RADIUS):
    """``dense``: -||x_ee - g|| (eq. 4.5 with the sign a reward needs); ``sparse``: 1 if reached else 0.

    Broadcasts over leading axes (HER relabelling)."""
    xp = _xp(achieved, desired)
    if reward == "dense":
        return -distance(achieved, desired)
    if reward == "sparse":
        return is_success(achieved, desired, radius).astype(xp.float32)
    raise ValueError(f"ur3e reward must be one of {REWARDS}, got {reward!r}")


def validate_options(reward: str, init: str, goal_sampler: str, success_radius: float,
                     hard_region: str = "none") -> None:
    if reward not in REWARDS:
        raise ValueError(f"ur3e reward must be one of {REWARDS}, got {reward!r}")
    if init not in INITS:
        raise ValueError(f"ur3e init must be one of {INITS}, got {init!r}")
    if goal_sampler not in GOAL_SAMPLERS:
        raise ValueError(f"ur3e goal_sampler must be one of {GOAL_SAMPLERS}, got {goal_sampler!r}")
    if not success_radius > 0:
        raise ValueError(f"ur3e success_radius must be > 0, got {success_radius!r}")
    if hard_region not in HARD_REGIONS:
        raise ValueError(f"ur3e hard_region must be one of {HARD_REGIONS}, got {hard_region!r}")


# -- model file -----------------------------------------------------------------------------------
def model_path() -> Path:
    """``models/ur3e.xml``: ``$ASP_JAX_UR3E_XML``, else package data (``asp_jax/models/``, for an
    installed wheel), else the repository's top-level ``models/`` next to the package."""
    here = Path(__file__).resolve()
    candidates = []
    if os.environ.get("ASP_JAX_UR3E_XML"):
        candidates.append(Path(os.environ["ASP_JAX_UR3E_XML"]))
    candidates += [here.parents[2] / "models" / "ur3e.xml", here.parents[3] / "models" / "ur3e.xml"]
    for c in candidates:
        if c.is_file():
            return c
    tried = ", ".join(str(c) for c in candidates)
    raise FileNotFoundError(f"UR3e model not found; tried {tried}. Set ASP_JAX_UR3E_XML to models/ur3e.xml.")


__all__ = [
    "ACTION_DIM", "GOAL_DIM", "INIT_DIM", "OBS_DIM", "MAX_DELTA", "JOINT_LOW", "JOINT_HIGH", "JOINT_NAMES",
    "N_FRAMES", "TIMESTEP", "compute_reward", "is_success", "make_obs", "model_path", "next_target",
    "scale_action", "spherical_goal", "uniform_goal", "sample_goal_from_unit", "in_goal_space",
]

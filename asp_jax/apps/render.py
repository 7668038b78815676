"""Offscreen videos of episodes (SPEC §4 outputs; issue 6): the arm, the goal as a sphere, a caption.

MuJoCo picks its OpenGL platform from ``MUJOCO_GL`` when ``mujoco`` is first imported, and by then the
caller (the CLI, which loads checkpoints through mujoco/MJX) has long imported it. So both the probe
(:func:`gl_backend`) and the rendering run in a child Python process started with ``MUJOCO_GL`` (and
``PYOPENGL_PLATFORM``) set: EGL first, then OSMesa, both of which work without a display. The child loads
only this file, not the ``asp_jax`` package, so it does not import JAX.

Videos are MP4 (H.264, yuv420p) through imageio + imageio-ffmpeg (whose wheel ships an ffmpeg binary),
or an animated GIF through Pillow when ffmpeg is not available or the output name ends in ``.gif``.
"""

from __future__ import annotations

import functools
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

BACKENDS = ("egl", "osmesa")
INSTALL_HINT = (
    "Install an offscreen OpenGL library (Debian/Ubuntu, as root):\n"
    "  apt-get install -y --no-install-recommends libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 libosmesa6\n"
    "(EGL: libegl1 libegl-mesa0 libgl1-mesa-dri; OSMesa: libosmesa6; software rendering, no GPU needed)."
)
ALICE_RGBA = (0.15, 0.45, 0.95, 0.6)
REACHED_RGBA = (0.1, 0.75, 0.25, 0.6)
MISSED_RGBA = (0.9, 0.15, 0.15, 0.6)
_PROBE = """
import mujoco
xml = '<mujoco><worldbody><light pos="0 0 1"/><geom size=".1"/></worldbody></mujoco>'
m = mujoco.MjModel.from_xml_string(xml)
r = mujoco.Renderer(m, 32, 32)
d = mujoco.MjData(m)
mujoco.mj_forward(m, d)
r.update_scene(d)
px = r.render()
r.close()
assert px.shape == (32, 32, 3) and px.max() > 0, "rendered a blank image"
print("ok")
"""


class GLBackendError(RuntimeError):
    """No offscreen OpenGL backend works; ``str(err)`` says what was tried and what to install."""


def _child_env(backend: str) -> dict[str, str]:
    env = dict(os.environ)
    env["MUJOCO_GL"] = backend
    env["PYOPENGL_PLATFORM"] = backend
    return env


@functools.cache
def gl_backend(candidates: tuple[str, ...] | None = None, timeout: float = 120.0) -> str:
    """The first ``MUJOCO_GL`` value (the user's own, then egl, osmesa) that renders in a child process.

    Raises :class:`GLBackendError` naming each backend's failure and the Debian packages to install.
    """
    if candidates is None:
        user = os.environ.get("MUJOCO_GL")
        candidates = tuple(dict.fromkeys(([user] if user else []) + list(BACKENDS)))
    tried = []
    for backend in candidates:
        try:
            res = subprocess.run([sys.executable, "-c", _PROBE], env=_child_env(backend), capture_output=True,
                                 text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            tried.append(f"  MUJOCO_GL={backend}: timed out after {timeout:.0f} s")
            continue
        if res.returncode == 0 and res.stdout.strip().endswith("ok"):
            return backend
        lines = [ln for ln in (res.stderr or res.stdout).strip().splitlines() if ln.strip()]
        tried.append(f"  MUJOCO_GL={backend}: {lines[-1] if lines else f'exit code {res.returncode}'}")
    raise GLBackendError("MuJoCo cannot render offscreen here; tried:\n" + "\n".join(tried) + "\n"
                         + INSTALL_HINT)


def _check_episodes(episodes: list[dict], nq: int) -> None:
    if not episodes:
        raise ValueError("render_trajectories: no episodes given")
    for i, ep in enumerate(episodes):
        missing = [k for k in ("qpos", "goal") if k not in ep]
        if missing:
            raise ValueError(f"episode {i}: missing key(s) {', '.join(missing)} (needs qpos, goal)")
        q, g = np.asarray(ep["qpos"]), np.asarray(ep["goal"])
        if q.ndim != 2 or q.shape[0] < 1 or not 1 <= q.shape[1] <= nq:
            raise ValueError(f"episode {i}: qpos has shape {q.shape}, expected [T >= 1, k <= nq = {nq}]")
        if not np.all(np.isfinite(q)) or not np.all(np.isfinite(g)):
            raise ValueError(f"episode {i}: qpos or goal has non-finite values")
        if g.shape != (3,):
            raise ValueError(f"episode {i}: goal has shape {g.shape}, expected [3] (x, y, z)")


def render_trajectories(model_xml_path: str | Path, episodes: list[dict], out_path: str | Path,
                        fps: int = 10, width: int = 640, height: int = 480, *, pause_frames: int = 5,
                        goal_radius: float = 0.05, camera: dict | None = None,
                        timeout: float = 600.0) -> Path:
    """Renders episodes one after another into a video; returns the file written.

    ``episodes``: dicts with ``qpos`` [T, k] (the first k <= nq coordinates, e.g. the UR3e's 6 arm
    joints; the rest stay at the model's ``qpos0``), ``goal`` [3] (world xyz), ``label`` (caption) and
    ``success`` (bool); optional ``role`` ``"alice"`` or ``"bob"`` (default: ``"alice"`` when the label
    starts with "alice"). Bob's goal is drawn green when he reached it and red when not, Alice's blue;
    the caption's colour bar tells Alice (blue) from Bob (grey). Each episode is followed by
    ``pause_frames`` copies of its last frame, so the video has ``sum(T) + pause_frames * len(episodes)``
    frames. ``camera``: free-camera overrides (``azimuth``, ``elevation``, ``distance``, ``lookat``).
    Width and height must be even (H.264). Falls back to a ``.gif`` beside ``out_path`` without ffmpeg.
    """
    model_xml_path, out_path = Path(model_xml_path), Path(out_path)
    if not model_xml_path.is_file():
        raise FileNotFoundError(f"{model_xml_path}: MuJoCo model file not found")
    if width % 2 or height % 2 or width < 16 or height < 16:
        raise ValueError(f"width, height = {width}, {height}: must be even and >= 16 (H.264 needs even)")
    import mujoco  # loading a model needs no OpenGL, so the caller's MUJOCO_GL does not matter here

    _check_episodes(episodes, mujoco.MjModel.from_xml_path(str(model_xml_path)).nq)
    backend = gl_backend()
    out_path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="asp_render_") as tmp:
        arrays = {}
        meta = {"model": str(model_xml_path.resolve()), "out": str(out_path.resolve()), "fps": fps,
                "width": width, "height": height, "pause_frames": pause_frames, "goal_radius": goal_radius,
                "camera": camera or {}, "episodes": []}
        for i, ep in enumerate(episodes):
            arrays[f"qpos_{i}"] = np.asarray(ep["qpos"], dtype=np.float64)
            arrays[f"goal_{i}"] = np.asarray(ep["goal"], dtype=np.float64)
            label = str(ep.get("label", f"episode {i + 1}"))
            role = ep.get("role") or ("alice" if label.lower().startswith("alice") else "bob")
            meta["episodes"].append({"label": label, "success": bool(ep.get("success", False)), "role": role})
        np.savez(Path(tmp) / "episodes.npz", **arrays)
        (Path(tmp) / "meta.json").write_text(json.dumps(meta))
        here = str(Path(__file__).resolve())
        code = ("import importlib.util, sys\n"
                f"spec = importlib.util.spec_from_file_location('_asp_render', {here!r})\n"
                "mod = importlib.util.module_from_spec(spec); spec.loader.exec_module(mod)\n"
                "mod._child_main(sys.argv[1])\n")
        res = subprocess.run([sys.executable, "-c", code, tmp], env=_child_env(backend), capture_output=True,
                             text=True, timeout=timeout)
    if res.returncode != 0:
        tail = "\n".join(res.stderr.strip().splitlines()[-15:])
        raise RuntimeError(f"rendering with MUJOCO_GL={backend} failed:\n{tail}")
    return Path(res.stdout.strip().splitlines()[-1])


# ---------------------------------------------------------------------------------------------------
# The child process: imports mujoco with MUJOCO_GL already set.


def _caption(frame: np.ndarray, text: str, bar_rgb: tuple[int, int, int]) -> np.ndarray:
    from PIL import Image, ImageDraw, ImageFont

    img = Image.fromarray(frame)
    draw = ImageDraw.Draw(img)
    size = max(10, frame.shape[0] // 24)
    try:
        font = ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        font = ImageFont.load_default()
    h = size + 8
    draw.rectangle([0, 0, frame.shape[1], h], fill=(0, 0, 0))
    draw.rectangle([0, 0, 6, h], fill=bar_rgb)
    draw.text((12, 3), text, fill=(255, 255, 255), font=font)
    return np.asarray(img)


def _frames(meta: dict, data: dict):
    import mujoco

    model = mujoco.MjModel.from_xml_path(meta["model"])
    w, h = meta["width"], meta["height"]
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, w)
    model.vis.global_.offheight = max(model.vis.global_.offheight, h)
    mjdata = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, h, w)
    cam = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, cam)
    cam.azimuth, cam.elevation = 135.0, -25.0
    goals = np.stack([data[f"goal_{i}"] for i in range(len(meta["episodes"]))])  # [N, 3]
    # look at the middle of the model and the goals, backed off until every goal is in view (a point d
    # from lookat needs distance > d / tan(fovy / 2))
    centre = np.array(cam.lookat)
    box = np.concatenate([goals, centre[None]])
    cam.lookat[:] = (box.min(0) + box.max(0)) / 2
    shift = float(np.linalg.norm(cam.lookat - centre))
    far = float(np.max(np.linalg.norm(goals - np.asarray(cam.lookat), axis=-1)))
    cam.distance = max(cam.distance + shift, 1.3 * far / np.tan(np.deg2rad(model.vis.global_.fovy) / 2))
    for k, v in meta["camera"].items():
        if k == "lookat":
            cam.lookat[:] = v
        else:
            setattr(cam, k, v)
    try:
        for i, ep in enumerate(meta["episodes"]):
            qpos, goal = data[f"qpos_{i}"], data[f"goal_{i}"]
            alice = ep["role"] == "alice"
            rgba = ALICE_RGBA if alice else (REACHED_RGBA if ep["success"] else MISSED_RGBA)
            bar = (40, 110, 240) if alice else (170, 170, 170)
            who = "Alice" if alice else "Bob"
            end = "goal proposed" if alice else ("goal reached" if ep["success"] else "goal not reached")
            frame = None
            for t in range(len(qpos)):
                mjdata.qpos[:] = model.qpos0
                mjdata.qpos[: qpos.shape[1]] = qpos[t]
                mujoco.mj_forward(model, mjdata)
                renderer.update_scene(mjdata, camera=cam)
                scn = renderer.scene
                if scn.ngeom < scn.maxgeom:
                    mujoco.mjv_initGeom(scn.geoms[scn.ngeom], mujoco.mjtGeom.mjGEOM_SPHERE,
                                        np.array([meta["goal_radius"], 0, 0]), goal, np.eye(3).ravel(),
                                        np.array(rgba, dtype=np.float32))
                    scn.ngeom += 1
                frame = _caption(renderer.render(), f"{who}: {ep['label']}   step {t + 1}/{len(qpos)}", bar)
                yield frame
            for _ in range(meta["pause_frames"]):
                yield _caption(frame, f"{who}: {ep['label']}   {end}", bar)
    finally:
        renderer.close()


def _write(frames, out: Path, fps: int) -> Path:
    try:
        import imageio.v2 as imageio
        import imageio_ffmpeg

        imageio_ffmpeg.get_ffmpeg_exe()
        have_ffmpeg = out.suffix.lower() != ".gif"
    except Exception:  # no imageio-ffmpeg or no binary: GIF through Pillow
        have_ffmpeg = False
    if have_ffmpeg:
        with imageio.get_writer(out, fps=fps, codec="libx264", pixelformat="yuv420p", macro_block_size=2,
                                ffmpeg_log_level="error") as writer:
            for f in frames:
                writer.append_data(f)
        return out
    from PIL import Image

    gif = out.with_suffix(".gif")
    images = [Image.fromarray(f) for f in frames]
    images[0].save(gif, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    if out.suffix.lower() != ".gif":
        print(f"imageio-ffmpeg is not available: wrote {gif} instead of {out}", file=sys.stderr)
    return gif


def _child_main(tmp: str) -> None:
    meta = json.loads((Path(tmp) / "meta.json").read_text())
    with np.load(Path(tmp) / "episodes.npz") as z:
        data = {k: z[k] for k in z.files}
    print(_write(_frames(meta, data), Path(meta["out"]), meta["fps"]))


__all__ = ["BACKENDS", "GLBackendError", "INSTALL_HINT", "gl_backend", "render_trajectories"]

"""Offscreen videos: a tiny inline arm (the real UR3e model is tested the same way through the CLI)."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from asp_jax.apps import render

ARM = """
<mujoco model="tiny_arm">
  <visual><headlight ambient="0.4 0.4 0.4"/></visual>
  <worldbody>
    <light pos="0 0 2" dir="0 0 -1"/>
    <geom type="plane" size="1 1 0.05" rgba="0.8 0.8 0.8 1"/>
    <body name="link1" pos="0 0 0.05">
      <joint name="j1" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03" rgba="0.3 0.3 0.7 1"/>
      <body name="link2" pos="0.3 0 0">
        <joint name="j2" type="hinge" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.025" rgba="0.7 0.5 0.2 1"/>
        <site name="ee" pos="0.25 0 0" size="0.02"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""
W, H = 160, 120


@pytest.fixture
def arm(tmp_path):
    path = tmp_path / "arm.xml"
    path.write_text(ARM)
    return path


def _episodes():
    sweep = np.stack([np.linspace(0, 1.5, 4), np.linspace(0, -0.8, 4)], 1)  # [T=4, nq=2]
    return [
        {"qpos": sweep, "goal": [0.3, 0.3, 0.3], "label": "goal 1", "success": True},
        {"qpos": sweep[:3, :1], "goal": [-0.2, 0.3, 0.2], "label": "goal 2", "success": False},  # k=1 < nq
    ]


def _backend_or_skip() -> str:
    try:
        return render.gl_backend()
    except render.GLBackendError as err:
        pytest.skip(f"no offscreen OpenGL backend works on this machine:\n{err}")


def _hue_pixels(frame: np.ndarray) -> tuple[int, int]:
    """(green, red) pixels; the arm's orange link (green/red ~ 0.7) counts as neither."""
    r, g, b = np.moveaxis(frame.astype(float), -1, 0)
    green = (g > 90) & (r < 0.6 * g) & (b < 0.6 * g)
    red = (r > 120) & (g < 0.45 * r) & (b < 0.45 * r)
    return int(green.sum()), int(red.sum())


def test_mp4_has_expected_frames_and_goal_colours(arm, tmp_path):
    _backend_or_skip()
    import imageio.v2 as imageio

    out = render.render_trajectories(arm, _episodes(), tmp_path / "v" / "video.mp4", fps=10, width=W,
                                     height=H, pause_frames=2, goal_radius=0.08)
    assert out == tmp_path / "v" / "video.mp4" and out.stat().st_size > 1000
    reader = imageio.get_reader(out, format="ffmpeg")
    frames = [f for f in reader]  # iterate: the reader's length is inf, so list(reader) fails
    reader.close()
    assert len(frames) == 4 + 3 + 2 * 2
    assert frames[0].shape == (H, W, 3)
    assert all(f.std() > 10 for f in frames), "a blank frame"
    g0, r0 = _hue_pixels(frames[0])  # Bob reached goal 1: green sphere
    g1, r1 = _hue_pixels(frames[7])  # goal 2 not reached: red sphere
    assert g0 > 30 and r0 < g0 / 4, (g0, r0)
    assert r1 > 30 and g1 < r1 / 4, (g1, r1)
    assert not np.array_equal(frames[0], frames[3]), "the arm did not move"


def test_gif_output(arm, tmp_path):
    _backend_or_skip()
    out = render.render_trajectories(arm, _episodes()[:1], tmp_path / "clip.gif", width=W, height=H,
                                     pause_frames=1)
    assert out.suffix == ".gif"
    with Image.open(out) as img:
        assert img.n_frames == 5 and img.size == (W, H)


def test_bad_inputs_fail_before_rendering(arm, tmp_path):
    eps = _episodes()
    with pytest.raises(FileNotFoundError, match="nope.xml"):
        render.render_trajectories(tmp_path / "nope.xml", eps, tmp_path / "v.mp4")
    with pytest.raises(ValueError, match=r"episode 1: qpos has shape \(3, 5\)"):
        render.render_trajectories(arm, [eps[0], {**eps[1], "qpos": np.zeros((3, 5))}], tmp_path / "v.mp4")
    with pytest.raises(ValueError, match="episode 0: goal has shape"):
        render.render_trajectories(arm, [{**eps[0], "goal": [1.0, 2.0]}], tmp_path / "v.mp4")
    with pytest.raises(ValueError, match="even"):
        render.render_trajectories(arm, eps, tmp_path / "v.mp4", width=161)
    with pytest.raises(ValueError, match="no episodes"):
        render.render_trajectories(arm, [], tmp_path / "v.mp4")
    assert not (tmp_path / "v.mp4").exists()


def test_no_backend_error_says_what_to_install():
    with pytest.raises(render.GLBackendError) as err:
        render.gl_backend(candidates=("no-such-gl",), timeout=60.0)
    msg = str(err.value)
    assert "MUJOCO_GL=no-such-gl" in msg and "apt-get install" in msg and "libosmesa6" in msg

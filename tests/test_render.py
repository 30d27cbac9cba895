"""Offscreen rendering (EGL): frame count, non-blank frames, determinism, MP4 decodes back."""

import imageio.v2 as imageio
import numpy as np
import pytest

from mjctl import runner, trajectory
from mjctl.controllers import make
from mjctl.render import FrameRenderer, RenderError, _load, frame_indices, render_video
from mjctl.tasks import registry


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    overrides = ["perch.staging_end_s=1.0", "perch.approach_end_s=2.0", "perch.duration_s=2.5",
                 "perch.climb_ramp_s=0.8", "perch.approach_ramp_s=0.8"]
    env = registry.load("perch.case1", seed=0, overrides=overrides)
    sc = env.task.scenario
    r = runner.run_episode(env, make("socc", sc.params, sc.cfg.sim.control_dt_s), "perch.case1")
    return trajectory.save(tmp_path_factory.mktemp("render") / "run.npz", r.arrays, r.meta)


def test_frame_indices_cover_duration_times_fps():
    t = np.arange(0, 2.5, 0.002)
    idx = frame_indices(t, 10.0)
    assert len(idx) == int((t[-1] - t[0]) * 10) and idx[0] == 0 and np.all(np.diff(idx) > 0)


def test_video_frames_count_decode_and_are_not_blank(run_file, tmp_path):
    out, n = render_video([run_file], tmp_path / "v.mp4", size=(160, 128), fps=10, progress=False)
    frames = list(imageio.get_reader(out, format="FFMPEG").iter_data())  # (its len() is inf)
    arrays, _ = trajectory.load(run_file)
    assert n == len(frames) == int((arrays["time"][-1] - arrays["time"][0]) * 10)
    assert frames[0].shape == (128, 160, 3)
    assert all(f.std() > 5 for f in frames)  # a scene, not a blank buffer
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).mean() > 1  # the vehicle moved


def test_same_state_renders_identically_and_compare_panels(run_file, tmp_path):
    run = _load(run_file)
    ren = FrameRenderer(run, 160, 128, "track", "fast")
    a, b = ren.render(run.qpos[10]), ren.render(run.qpos[10])
    ren.close()
    assert np.array_equal(a, b)
    out, _ = render_video([run_file, run_file], tmp_path / "c.mp4", size=(320, 128), fps=4, progress=False)
    assert next(iter(imageio.get_reader(out, format="FFMPEG"))).shape == (128, 320, 3)


def test_bad_camera_is_a_clear_error(run_file, tmp_path):
    with pytest.raises(RenderError, match="cameras are .*track"):
        render_video([run_file], tmp_path / "x.mp4", camera="nope", size=(64, 64), progress=False)


def test_a_carrier_landing_renders_from_the_chase_and_lso_cameras(tmp_path):
    """The last seconds of an approach: the chase camera keeps the aircraft in view (its
    centre changes little while the ship grows), the LSO camera sees the ship and the sky."""
    task = "carrier.experiment2"
    over = ["approach.time_to_touchdown_s=1.5", "approach.duration_s=1.0", "wind.enabled=false"]
    env = registry.load(task, seed=0, overrides=over)
    r = runner.run_episode(env, make("ptc", env.task.scenario.params, 0.01), task)
    path = trajectory.save(tmp_path / "landing.npz", r.arrays, r.meta)
    run = _load(path)
    for camera in ("chase", "lso"):
        ren = FrameRenderer(run, 160, 96, camera, "fast")
        first, last = ren.render(run.qpos[0]), ren.render(run.qpos[-1])
        ren.close()
        assert first.std() > 10 and last.std() > 10, camera
        assert np.abs(first.astype(int) - last.astype(int)).mean() > 1, camera  # the scene moved

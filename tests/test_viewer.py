"""The web viewer: geometry from the embedded model, replay helpers, and the page in Chromium."""

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import mujoco
import numpy as np
import pytest

from mjctl import runner, trajectory, viewer
from mjctl.controllers import make
from mjctl.tasks import registry

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_FLAGS = ["--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--no-first-run", "--disable-quic"]


def _primitives_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string("""
    <mujoco><worldbody>
      <geom name="box" type="box" size="0.1 0.2 0.3"/>
      <geom name="sphere" type="sphere" size="0.25"/>
      <geom name="capsule" type="capsule" size="0.05 0.4"/>
      <geom name="cylinder" type="cylinder" size="0.07 0.2"/>
      <geom name="ellipsoid" type="ellipsoid" size="0.1 0.2 0.3"/>
      <geom name="plane" type="plane" size="2 3 0.1"/>
      <geom name="hidden" type="sphere" size="0.1" group="4"/>
    </worldbody></mujoco>""")


@pytest.mark.parametrize("name, half_extent", [
    ("box", (0.1, 0.2, 0.3)), ("sphere", (0.25, 0.25, 0.25)), ("capsule", (0.05, 0.05, 0.45)),
    ("cylinder", (0.07, 0.07, 0.2)), ("ellipsoid", (0.1, 0.2, 0.3)), ("plane", (2.0, 3.0, 0.0))])
def test_geom_meshes_have_the_extent_of_the_mujoco_geom(name, half_extent):
    """MuJoCo's size conventions: half-sizes, radius, (radius, half-length) along z."""
    model = _primitives_model()
    v, f = viewer.geom_mesh(model, model.geom(name).id)
    np.testing.assert_allclose(v.max(axis=0), half_extent, atol=1e-9)
    np.testing.assert_allclose(v.min(axis=0), -np.asarray(half_extent), atol=1e-9)
    assert f.min() >= 0 and f.max() < len(v)


def test_only_visible_groups_are_drawn():
    model = _primitives_model()
    drawn = {model.geom(g).name for g in viewer.drawn_geoms(model)}
    assert "hidden" not in drawn and {"box", "plane"} <= drawn


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    """Short perching runs of two controllers, same seed, as trajectory files."""
    out = tmp_path_factory.mktemp("runs")
    over = ["perch.staging_end_s=1.0", "perch.approach_end_s=2.0", "perch.duration_s=3.0",
            "perch.climb_ramp_s=0.8", "perch.approach_ramp_s=0.8"]
    paths = []
    for name in ("asocc", "tsmc"):
        env = registry.load("perch.case1", seed=0, overrides=over)
        res = runner.run_episode(env, make(name, env.task.scenario.params, 0.002), "perch.case1")
        paths.append(trajectory.save(out / f"{name}.npz", res.arrays, res.meta))
    return paths


def test_replay_poses_follow_the_recorded_free_joint(two_runs):
    run = viewer.load_run(two_runs[0], viewer.PALETTE[0])
    body = run.model.body("quadrotor").id
    np.testing.assert_allclose(run.body_pos[:, body], run.arrays["qpos"][:, :3], atol=1e-12)
    q = run.arrays["qpos"][:, 3:7] / np.linalg.norm(run.arrays["qpos"][:, 3:7], axis=1, keepdims=True)
    same = np.abs((run.body_quat[:, body] * q).sum(axis=1))  # q and -q are one rotation
    np.testing.assert_allclose(same, 1.0, atol=1e-12)
    assert run.index_at(1.0) == int(np.searchsorted(run.time, 1.0 + 1e-9)) - 1
    assert run.index_at(-5.0) == 0 and run.index_at(1e9) == len(run.time) - 1


def test_series_and_waypoints(two_runs):
    run = viewer.load_run(two_runs[0], viewer.PALETTE[0])
    names = viewer.series_names(run.arrays)
    assert "err/pitch" in names and "ctrl[3]" in names and "qpos[0]" not in names
    np.testing.assert_array_equal(viewer.series(run.arrays, "ctrl[2]"), run.arrays["ctrl"][:, 2])
    assert viewer.series(run.arrays, "nope/x") is None
    ref = np.concatenate([np.zeros((5, 3)), np.linspace([0, 0, 0], [1, 0, 1], 10), np.tile([1.0, 0, 1], (5, 1))])
    np.testing.assert_allclose(viewer.waypoints(ref), [[0, 0, 0], [1, 0, 1]])


def test_contact_forces_of_a_resting_vehicle_carry_its_weight():
    """Resting on its legs with the rotors off, the floor contacts sum to m g, straight up."""
    sc = registry.entry("perch.case1").scenario(registry.config("perch.case1"))
    model = sc.build_model()
    data = mujoco.MjData(model)
    data.qpos[:] = sc.initial_qpos(1)[0]
    for _ in range(2000):  # settle
        mujoco.mj_step(model, data)
    arrays = {"qpos": data.qpos[None].copy(), "qvel": data.qvel[None].copy(), "act": data.act[None].copy(),
              "ctrl": np.zeros((1, model.nu))}
    points, forces = viewer.contacts(model, mujoco.MjData(model), arrays, 0)
    weight = float(model.body_subtreemass[sc.body_id]) * -model.opt.gravity[2]
    assert len(points) >= 3 and np.all(np.abs(points[:, 2]) < 1e-3)
    np.testing.assert_allclose(forces.sum(axis=0), [0.0, 0.0, weight], atol=0.01 * weight)


def test_bad_paths_and_hosts():
    with pytest.raises(viewer.ViewerError, match="no such file"):
        viewer.resolve_paths(["/nonexistent/run.npz"])
    with pytest.raises(viewer.ViewerError, match="not a study folder"):
        viewer.resolve_paths([str(Path(__file__).parent)])
    assert viewer.check_host("127.0.0.1") and viewer.check_host("::1") and viewer.check_host("localhost")
    assert not viewer.check_host("0.0.0.0") and not viewer.check_host("192.168.1.4")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _canvas(png: bytes) -> np.ndarray:
    import imageio.v3 as iio

    img = iio.imread(png).astype(float)[..., :3]
    return img[200:, :900]  # the 3D view, left of the GUI panel and below the notification


@pytest.mark.skipif(not os.path.exists(CHROMIUM) and not os.environ.get("MJCTL_REQUIRE_BROWSER"),
                    reason="Debian chromium not installed (make test installs it)")
def test_the_viewer_page_in_chromium(two_runs, tmp_path):
    """mjctl view serves a page whose WebGL scene is drawn, moves with the frame slider, and
    asks for nothing beyond the loopback address."""
    from playwright.sync_api import sync_playwright

    port = _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "mjctl", "view", *map(str, two_runs), "--no-browser",
                             "--port", str(port)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        url = f"http://127.0.0.1:{port}"
        for _ in range(100):
            try:
                urllib.request.urlopen(url, timeout=1)
                break
            except OSError:
                assert proc.poll() is None, proc.stdout.read().decode()
                time.sleep(0.2)
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_FLAGS)
            page = browser.new_page(viewport={"width": 1280, "height": 800})
            requests: list[str] = []
            page.on("request", lambda r: requests.append(r.url))
            page.goto(url)
            page.wait_for_selector("canvas", timeout=30_000)
            page.wait_for_selector("text=asocc seed 0", timeout=30_000)
            time.sleep(3.0)
            first = _canvas(page.screenshot())
            assert first.std() > 5.0, "the WebGL canvas is blank"
            last = len(trajectory.load(two_runs[0])[0]["time"]) - 1
            thumb = page.get_by_role("slider").first  # the frame slider
            thumb.focus()
            thumb.press("End")
            page.wait_for_selector(f"text=frame {last} / {last}", timeout=15_000)
            time.sleep(2.0)
            second = _canvas(page.screenshot())
            (tmp_path / "first.png").write_bytes(page.screenshot())
            browser.close()
        changed = np.abs(first - second).max(axis=2) > 30
        assert changed.mean() > 1e-4, "moving the frame slider did not change the scene"
        hosts = {u.split("/")[2] for u in requests if u.startswith(("http:", "https:", "ws:", "wss:"))}
        assert hosts == {f"127.0.0.1:{port}"}, f"requests left loopback: {sorted(hosts)}"
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def test_live_view_poses_the_model_and_a_study_folder_opens_with_its_picker(two_runs, tmp_path):
    """Server side, no browser: run --view's live updates, and a study folder's trial and
    controller picker."""
    sc = registry.entry("perch.case1").scenario(registry.config("perch.case1"))
    v = viewer.start([], port=_free_port(), live_model_xml=sc.spec_xml)
    try:
        qpos = np.array([0.3, -0.2, 0.9, 1.0, 0.0, 0.0, 0.0])
        v.live_update(0, qpos, min_interval_s=0.0)
        np.testing.assert_allclose(v.bodies[0][1].position, qpos[:3])
    finally:
        v.server.stop()
    study = tmp_path / "study"
    for i, (ctrl, path) in enumerate(zip(("tsmc", "asocc"), two_runs, strict=True)):
        (study / ctrl).mkdir(parents=True)
        shutil.copy(path, study / ctrl / "trial_00000.npz")
        shutil.copy(path, study / ctrl / f"trial_0000{i + 1}.npz")
    (study / "summary.json").write_text('{"results": {"asocc": {}, "tsmc": {}}}')
    v = viewer.start([str(study)], port=_free_port())
    try:
        assert [r.label for r in v.runs] == ["asocc", "tsmc"]  # the study's order
        v.controller_pick["tsmc"].value = False
        assert [r.label for r in v.runs] == ["asocc"]
        v.trial_pick.value = "2"  # only asocc has trial 2
        assert [r.label for r in v.runs] == ["asocc"]
        v.slider.value = 700
        v.show_frame(700)
        run = v.runs[0]
        np.testing.assert_allclose(v.bodies[0][1].position, run.body_pos[run.index_at(float(v.time[700])), 1])
    finally:
        v.server.stop()


def test_the_followed_vehicle_is_the_free_body_not_the_ship():
    from mjctl import assets
    from mjctl.arresting_gear import CarrierGeometry

    spec = mujoco.MjSpec.from_file(str(assets.path("scenes", "carrier_landing.xml")))
    CarrierGeometry().add_to_spec(spec)
    model = spec.compile()
    assert model.body(viewer.vehicle_body(model)).name == "a4"
    sc = registry.entry("perch.case1").scenario(registry.config("perch.case1"))
    assert sc.build_model().body(viewer.vehicle_body(sc.build_model())).name == "quadrotor"


def test_a_carrier_landing_in_the_viewer_follows_the_aircraft_and_draws_the_wind(tmp_path):
    """Server side: a carrier run's bodies (ship and A-4) move with the recording, the followed
    body is the aircraft, and the disturbance arrow is the recorded wind, scaled to its size."""
    from mjctl import runner, trajectory
    from mjctl.controllers import make

    task, over = "carrier.experiment2", ["approach.duration_s=0.5", "wind.gust_start_s=0.0", "wind.gust_duration_s=1.0"]
    env = registry.load(task, seed=0, overrides=over)
    r = runner.run_episode(env, make("ptc", env.task.scenario.params, 0.01), task)
    path = trajectory.save(tmp_path / "landing.npz", r.arrays, r.meta)
    v = viewer.start([str(path)], port=_free_port())
    try:
        run = v.runs[0]
        assert run.model.body(run.vehicle).name == "a4" and 10.0 < run.size_m < 20.0  # a 12 m aircraft
        k = len(run.time) - 1
        v.show_frame(k)
        np.testing.assert_allclose(v.bodies[0][run.vehicle].position, r.arrays["qpos"][k, 1:4])
        ship = run.model.body("ship").id
        assert run.body_pos[k, ship, 0] > run.body_pos[0, ship, 0] + 4.0  # sailing at 10 m/s
        assert any(name.endswith("/disturbance") for name in v._overlays)
    finally:
        v.server.stop()

"""``mjctl view``: browse trajectory files in a web page (viser), headless-friendly.

The scene is drawn from the MJCF embedded in each trajectory (``meta["model_xml"]``): every
visible geom (MuJoCo groups 0-2) becomes a mesh, static ones once, moving ones under a frame
per body whose pose comes from ``mj_kinematics`` at each recorded ``qpos``.  Several runs play
in one scene in their own colours (the five controllers of a study on one seed, say), with
their reference paths and waypoints, flown trails, contact points and contact-force arrows
(from ``mj_forward`` at the recorded state), the injected disturbance vector, and time-series
plots of any channel with a marker that follows the frame slider.  A study folder opens with a
picker of trial and controllers.  The server binds 127.0.0.1 unless told otherwise; its client
is served from the viser package (no internet needed).
"""

from __future__ import annotations

import ipaddress
import json
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from mjctl import trajectory
from mjctl.render import vehicle_body, vehicle_size

PALETTE = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75),
           (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207))
VISIBLE_GROUPS = 3  # MuJoCo's viewer shows geom groups 0, 1 and 2 by default
SPEEDS = ("0.1", "0.25", "0.5", "1", "2", "4")
# arrows are scaled to the vehicle, so that a quadrotor and a carrier aircraft both read: a
# contact force of the vehicle's weight is FORCE_ARROW_SIZES vehicle sizes long, a disturbance
# acceleration of 1 g and a wind of 10 m/s are one vehicle size
FORCE_ARROW_SIZES = 2.0
ACCEL_ARROW_PER_G = 1.0
WIND_ARROW_PER_10MPS = 1.0
FOLLOW_OFFSET_M = np.array([-0.15, -0.45, 0.12])  # follow camera's start: behind-left of and above the vehicle


class ViewerError(ValueError):
    """A path or option the viewer cannot use; the message says which and why in one line."""


# ---------------------------------------------------------------------------- geometry
def _lathe(profile: np.ndarray, segments: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """Surface of revolution about z of ``profile`` (m, 2) = (radius, z) rows, top to bottom."""
    phi = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)
    r, z = profile[:, 0:1], profile[:, 1:2]
    verts = np.stack([r * np.cos(phi), r * np.sin(phi), np.broadcast_to(z, (len(profile), segments))], axis=2)
    faces = []
    for i in range(len(profile) - 1):
        for j in range(segments):
            a, b = i * segments + j, i * segments + (j + 1) % segments
            c, d = a + segments, b + segments
            faces += [(a, c, b), (b, c, d)]
    return verts.reshape(-1, 3), np.asarray(faces, np.int64)


def _hemisphere_profile(radius: float, offset: float, top: bool, rings: int = 8) -> np.ndarray:
    """(radius, z) rows of a hemisphere centred at z = offset: top from its pole down to the
    equator, bottom from the equator down to its pole."""
    theta = np.linspace(0.0, np.pi / 2, rings + 1) if top else np.linspace(np.pi / 2, np.pi, rings + 1)
    return np.stack([radius * np.sin(theta), offset + radius * np.cos(theta)], axis=1)


def geom_mesh(model: mujoco.MjModel, geom: int) -> tuple[np.ndarray, np.ndarray]:
    """Triangle mesh (vertices (v, 3) m in the geom frame, faces (f, 3)) of one geom.

    MuJoCo's conventions: box half-sizes, sphere radius, capsule and cylinder (radius,
    half-length) along local z, ellipsoid radii, plane half-extents (0 = infinite, drawn 10 m).
    """
    t, size = int(model.geom_type[geom]), model.geom_size[geom]
    g = mujoco.mjtGeom
    if t == g.mjGEOM_BOX:
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
        faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                          [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
        return signs * size, faces
    if t == g.mjGEOM_PLANE:
        hx, hy = (s if s > 0 else 10.0 for s in size[:2])
        return np.array([[-hx, -hy, 0], [hx, -hy, 0], [hx, hy, 0], [-hx, hy, 0]], float), np.array([[0, 1, 2], [0, 2, 3]])
    if t in (g.mjGEOM_SPHERE, g.mjGEOM_ELLIPSOID):
        prof = np.concatenate([_hemisphere_profile(1.0, 0.0, True), _hemisphere_profile(1.0, 0.0, False)[1:]])
        v, f = _lathe(prof)
        return v * (size[:3] if t == g.mjGEOM_ELLIPSOID else size[0]), f
    if t == g.mjGEOM_CAPSULE:
        r, h = size[0], size[1]
        return _lathe(np.concatenate([_hemisphere_profile(r, h, True), _hemisphere_profile(r, -h, False)]))
    if t == g.mjGEOM_CYLINDER:
        r, h = size[0], size[1]
        return _lathe(np.array([[0.0, h], [r, h], [r, -h], [0.0, -h]]))
    if t == g.mjGEOM_MESH:
        m = int(model.geom_dataid[geom])
        va, vn = model.mesh_vertadr[m], model.mesh_vertnum[m]
        fa, fn = model.mesh_faceadr[m], model.mesh_facenum[m]
        return model.mesh_vert[va:va + vn].astype(float), model.mesh_face[fa:fa + fn].astype(np.int64)
    raise ViewerError(f"geom {geom}: type {t} is not drawn by the viewer (heightfields and SDFs are not supported)")


def geom_color(model: mujoco.MjModel, geom: int) -> tuple[tuple[int, int, int], float]:
    """(RGB 0-255, opacity) of a geom: its material's colour where it has one."""
    mat = int(model.geom_matid[geom])
    rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[geom]
    return tuple(int(round(255 * c)) for c in rgba[:3]), float(rgba[3])


def drawn_geoms(model: mujoco.MjModel) -> list[int]:
    """Geoms the viewer draws: visible groups, not fully transparent."""
    return [g for g in range(model.ngeom) if model.geom_group[g] < VISIBLE_GROUPS and geom_color(model, g)[1] > 0]


# ---------------------------------------------------------------------------- runs
@dataclass
class Run:
    """One trajectory prepared for the viewer: its arrays, metadata, model and body poses."""

    label: str
    path: str
    arrays: dict[str, np.ndarray]
    meta: dict
    model: mujoco.MjModel
    color: tuple[int, int, int]
    body_pos: np.ndarray  # (K, nbody, 3) world
    body_quat: np.ndarray  # (K, nbody, 4) wxyz, world

    @property
    def vehicle(self) -> int:
        """The body the camera follows and the flown path traces: the first free-joint body
        (a ship on a slide joint, a wall, a deck are not it)."""
        return vehicle_body(self.model)

    def vehicle_pos(self, i: int | slice = slice(None)) -> np.ndarray:
        return self.body_pos[i, self.vehicle]

    @property
    def time(self) -> np.ndarray:
        return self.arrays["time"]

    @property
    def size_m(self) -> float:
        """The vehicle's size, m (``render.vehicle_size``)."""
        return vehicle_size(self.model)

    @property
    def weight_n(self) -> float:
        return float(self.model.body_subtreemass[self.vehicle] * np.linalg.norm(self.model.opt.gravity))

    def index_at(self, t: float) -> int:
        """The sample at or just before time t (clamped to the run)."""
        return int(np.clip(np.searchsorted(self.time, t + 1e-9) - 1, 0, len(self.time) - 1))


def _compile(xml: str, where: str) -> mujoco.MjModel:
    try:
        return mujoco.MjModel.from_xml_string(xml)
    except ValueError as exc:
        raise ViewerError(f"{where}: its embedded model does not compile ({str(exc).splitlines()[0]})") from None


def body_poses(model: mujoco.MjModel, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World positions (K, nbody, 3) and quaternions (K, nbody, 4) of every body at each qpos."""
    data = mujoco.MjData(model)
    pos = np.empty((qpos.shape[0], model.nbody, 3))
    quat = np.empty((qpos.shape[0], model.nbody, 4))
    for k, q in enumerate(qpos):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        pos[k], quat[k] = data.xpos, data.xquat
    return pos, quat


def load_run(path: str | Path, color: tuple[int, int, int], label: str | None = None) -> Run:
    """Load a trajectory file and prepare it for the viewer (TrajectoryError if unreadable)."""
    arrays, meta = trajectory.load(path)
    return run_from_arrays(arrays, meta, color, str(path), label)


def run_from_arrays(arrays: dict[str, np.ndarray], meta: dict, color: tuple[int, int, int], path: str = "",
                    label: str | None = None) -> Run:
    """A viewer run from a trajectory's arrays and metadata (as ``trajectory.load`` returns)."""
    if not meta.get("model_xml"):
        raise ViewerError(f"{path}: the trajectory carries no model (meta.model_xml); re-run it with this mjctl")
    model = _compile(meta["model_xml"], path)
    if arrays["qpos"].shape[1] != model.nq:
        raise ViewerError(f"{path}: qpos has {arrays['qpos'].shape[1]} columns, its model has nq = {model.nq}")
    label = label or f"{meta.get('controller', '?')} seed {meta.get('seed', '?')}"
    pos, quat = body_poses(model, arrays["qpos"])
    return Run(label, str(path), arrays, meta, model, color, pos, quat)


def study_index(folder: Path) -> dict[str, dict[int, Path]]:
    """controller -> seed -> trajectory path, for a study folder (``<controller>/trial_<seed>.npz``)."""
    index: dict[str, dict[int, Path]] = {}
    for f in sorted(folder.glob("*/trial_*.npz")):
        try:
            seed = int(f.stem.split("_", 1)[1])
        except ValueError:
            continue
        index.setdefault(f.parent.name, {})[seed] = f
    try:  # the study's own controller order (summary.json), else alphabetical
        order = list(json.loads((folder / "summary.json").read_text())["results"])
    except (OSError, ValueError, KeyError, TypeError):
        order = []
    return {c: index[c] for c in [c for c in order if c in index] + [c for c in index if c not in order]}


def series_names(arrays: dict[str, np.ndarray]) -> list[str]:
    """Plottable scalar series of a trajectory: ``name`` for (K,) arrays, ``name[i]`` per column."""
    names = []
    for key, a in arrays.items():
        if key in ("time", "qpos", "qvel") or a.ndim > 2:
            continue
        names += [key] if a.ndim == 1 else [f"{key}[{i}]" for i in range(a.shape[1])]
    return names


def series(arrays: dict[str, np.ndarray], name: str) -> np.ndarray | None:
    """The (K,) samples of ``series_names`` entry ``name``, or None if the run lacks it."""
    key, _, col = name.partition("[")
    if key not in arrays:
        return None
    a = arrays[key]
    if not col:
        return a.astype(float) if a.ndim == 1 else None
    i = int(col.rstrip("]"))
    return a[:, i].astype(float) if a.ndim == 2 and i < a.shape[1] else None


def waypoints(ref_pos: np.ndarray, tol: float = 1e-6) -> np.ndarray:
    """Distinct points where the reference position rests (hold points of the mission), (m, 3)."""
    still = np.r_[True, np.linalg.norm(np.diff(ref_pos, axis=0), axis=1) < tol]
    out: list[np.ndarray] = []
    for p in ref_pos[still]:
        if not out or np.linalg.norm(p - out[-1]) > 1e-3:
            out.append(p)
    return np.asarray(out).reshape(-1, 3)


def contacts(model: mujoco.MjModel, data: mujoco.MjData, arrays: dict[str, np.ndarray], k: int
             ) -> tuple[np.ndarray, np.ndarray]:
    """Contact points (m, 3) and the contact force on the moving body (m, 3) N, world frame,
    at sample k: ``mj_forward`` at the recorded qpos, qvel, act and ctrl (the force models'
    wrench is not recorded, so forces are those of the state without it)."""
    data.qpos[:] = arrays["qpos"][k]
    data.qvel[:] = arrays["qvel"][k]
    if model.na:
        data.act[:] = arrays["act"][k][:model.na]
    if model.nu:
        data.ctrl[:] = arrays["ctrl"][k][:model.nu]
    mujoco.mj_forward(model, data)
    points, forces = np.zeros((data.ncon, 3)), np.zeros((data.ncon, 3))
    f6 = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        mujoco.mj_contactForce(model, data, i, f6)
        world = c.frame.reshape(3, 3).T @ f6[:3]  # force of geom1 on geom2
        on_geom2 = model.geom_bodyid[c.geom2] != 0
        points[i], forces[i] = c.pos, world if on_geom2 else -world
    return points, forces


# ---------------------------------------------------------------------------- the viewer
class Viewer:
    """A viser scene and GUI over a list of runs, or over a study folder (see module doc)."""

    def __init__(self, server, runs: list[Run] | None = None, study: Path | None = None):
        self.server = server
        self.runs: list[Run] = []
        self.index = study_index(study) if study is not None else {}
        self._lock = threading.RLock()
        self._nodes: list = []  # scene and GUI handles of the runs on show
        self._overlays: dict[str, object] = {}  # per-frame scene nodes by name
        self._data: dict[int, mujoco.MjData] = {}
        scene = server.scene
        scene.set_up_direction("+z")
        scene.configure_environment_map(hdri=None)  # drei's presets would fetch HDRIs from a CDN
        scene.configure_default_lights(enabled=True, cast_shadow=False)  # shadows: slow in software WebGL
        scene.add_light_hemisphere("/lights/sky", sky_color=(235, 240, 255), ground_color=(90, 80, 70), intensity=1.2)
        self._build_gui()
        if runs:
            self.set_runs(runs)
        elif self.index:
            self._load_study_selection()

    # GUI ---------------------------------------------------------------------
    def _build_gui(self) -> None:
        gui = self.server.gui
        with gui.add_folder("Playback"):
            self.slider = gui.add_slider("frame", min=0, max=1, step=1, initial_value=0)
            self.play = gui.add_checkbox("play", initial_value=False)
            self.speed = gui.add_dropdown("speed", SPEEDS, initial_value="1")
            self.loop = gui.add_checkbox("loop", initial_value=True)
            self.follow = gui.add_checkbox("follow camera", initial_value=False)
            self.readout = gui.add_markdown("")
        with gui.add_folder("Show"):
            self.show_ref = gui.add_checkbox("reference path", initial_value=True)
            self.show_trail = gui.add_checkbox("flown path", initial_value=True)
            self.show_contacts = gui.add_checkbox("contacts", initial_value=True)
            self.show_dist = gui.add_checkbox("disturbance", initial_value=True)
        if self.index:
            with gui.add_folder("Study"):
                seeds = sorted({s for per in self.index.values() for s in per})
                self.trial_pick = gui.add_dropdown("trial", [str(s) for s in seeds], initial_value=str(seeds[0]))
                self.controller_pick = {c: gui.add_checkbox(c, initial_value=True) for c in self.index}
                self.trial_pick.on_update(lambda _: self._load_study_selection())
                for box in self.controller_pick.values():
                    box.on_update(lambda _: self._load_study_selection())
        self.runs_folder = gui.add_folder("Runs")
        self.plots_folder = gui.add_folder("Plots")
        with self.plots_folder:
            self.plot_pick = [gui.add_dropdown(f"plot {i + 1}", ("-",), initial_value="-") for i in range(2)]
        self.plots: list = [None, None]
        self._plot_lines: list = [None, None]
        self.slider.on_update(lambda _: self.show_frame(int(self.slider.value)))
        for box in (self.show_ref, self.show_trail, self.show_contacts, self.show_dist):
            box.on_update(lambda _: self._refresh_overlays())
        for i, pick in enumerate(self.plot_pick):
            pick.on_update(lambda _, i=i: self._update_plot(i))
        self.follow.on_update(lambda _: self._start_following())

    def _load_study_selection(self) -> None:
        seed = int(self.trial_pick.value)
        chosen = [c for c, box in self.controller_pick.items() if box.value and seed in self.index[c]]
        runs = [load_run(self.index[c][seed], PALETTE[i % len(PALETTE)], label=c)
                for i, c in enumerate(self.index) if c in chosen]
        self.set_runs(runs)

    # runs --------------------------------------------------------------------
    def set_runs(self, runs: list[Run]) -> None:
        """Replace the runs on show (scene, legend, plots, slider range)."""
        with self._lock:
            for node in self._nodes:
                node.remove()
            self._nodes = []
            self._drop(*list(self._overlays))
            self.runs = runs
            self._data = {}
            if not runs:
                self.readout.content = "no run selected"
                return
            self._tint = len(runs) > 1
            self.time = max((run.time for run in runs), key=len)
            self._add_world(runs[0].model)
            self.bodies: list[list] = []
            for r, run in enumerate(runs):
                self.bodies.append(self._add_vehicle(r, run))
                self._add_paths(r, run)
            self.slider.max = max(len(self.time) - 1, 1)
            self._add_legend()
            self._frame_camera()
            names = list(dict.fromkeys(n for run in runs for n in series_names(run.arrays)))
            default = [n for n in ("err/pitch", "ctrl[0]") if n in names] or names[:2]
            for i, pick in enumerate(self.plot_pick):
                pick.options = tuple(names) or ("-",)
                pick.value = default[i] if i < len(default) else names[0]
                self._update_plot(i)
            self._refresh_overlays()

    def _add_world(self, model: mujoco.MjModel) -> None:
        scene = self.server.scene
        for g in drawn_geoms(model):
            if model.geom_bodyid[g] != 0:
                continue
            v, f = geom_mesh(model, g)
            color, alpha = geom_color(model, g)
            self._nodes.append(scene.add_mesh_simple(
                f"/world/geom{g}", v, f, color=color, opacity=alpha if alpha < 1 else None, side="double",
                cast_shadow=False, receive_shadow=False, position=model.geom_pos[g], wxyz=model.geom_quat[g]))

    def _add_vehicle(self, r: int, run: Run) -> list:
        scene, model = self.server.scene, run.model
        frames = [None] * model.nbody
        for b in range(1, model.nbody):
            frames[b] = scene.add_frame(f"/runs/r{r}/body{b}", show_axes=False)
            self._nodes.append(frames[b])
        for g in drawn_geoms(model):
            b = int(model.geom_bodyid[g])
            if b == 0:
                continue
            v, f = geom_mesh(model, g)
            color, alpha = geom_color(model, g)
            if self._tint:
                color = run.color
            # a child of the body's frame: removed with it
            scene.add_mesh_simple(f"/runs/r{r}/body{b}/geom{g}", v, f, color=color,
                                  opacity=alpha if alpha < 1 else None, side="double", cast_shadow=False,
                                  receive_shadow=False, position=model.geom_pos[g], wxyz=model.geom_quat[g])
        return frames

    def _add_paths(self, r: int, run: Run) -> None:
        scene = self.server.scene
        a = run.arrays
        com = run.vehicle_pos()
        if len(com) > 1:
            self._nodes.append(scene.add_line_segments(
                f"/paths/r{r}/flown", np.stack([com[:-1], com[1:]], axis=1), run.color, thickness=0.015 * run.size_m))
        if "ref/position" in a and len(a["ref/position"]) > 1:
            ref = a["ref/position"]
            light = tuple(int(0.5 * c + 127) for c in run.color)
            self._nodes.append(scene.add_line_segments(
                f"/paths/r{r}/reference", np.stack([ref[:-1], ref[1:]], axis=1), light, thickness=0.01 * run.size_m))
            wp = waypoints(ref)
            if len(wp):
                self._nodes.append(scene.add_point_cloud(f"/paths/r{r}/waypoints", wp, light, point_size=0.1 * run.size_m,
                                                         point_shape="circle"))

    def _add_legend(self) -> None:
        gui = self.server.gui
        with self.runs_folder:
            for r, run in enumerate(self.runs):
                hexc = _hex(run.color)
                status = run.meta.get("status", "?")
                md = gui.add_markdown(f"<span style='color:{hexc}'>&#9632;</span> **{run.label}** ({status})")
                box = gui.add_checkbox(f"show {run.label}", initial_value=True)
                box.on_update(lambda _, r=r, box=box: self._set_run_visible(r, box.value))
                self._nodes += [md, box]

    def _set_run_visible(self, r: int, visible: bool) -> None:
        for frame in self.bodies[r][1:]:
            frame.visible = visible
        for node in self._nodes:
            if getattr(node, "name", "").startswith((f"/paths/r{r}/", f"/overlay/r{r}/")):
                node.visible = visible

    def _refresh_overlays(self) -> None:
        for node in self._nodes:
            name = getattr(node, "name", "")
            if name.endswith(("/reference", "/waypoints")):
                node.visible = bool(self.show_ref.value)
            elif name.endswith("/flown"):
                node.visible = bool(self.show_trail.value)
        if self.runs:
            self.show_frame(int(self.slider.value))

    # plots -------------------------------------------------------------------
    def _update_plot(self, i: int) -> None:
        """(Re)draw plot i: the chosen series of every run, with a marker at the current frame
        (a second copy of each line that draws only the point of the frame: uPlot's
        ``points.filter``; NaN gaps would break its auto-range)."""
        from viser import uplot

        name = self.plot_pick[i].value
        if self.plots[i] is not None:
            self.plots[i].remove()
            self.plots[i] = None
        if not self.runs or name == "-":
            return
        t = self.time
        lines, specs = [], []
        for run in self.runs:
            y = series(run.arrays, name)
            if y is None:
                continue
            lines.append(np.nan_to_num(np.interp(t, run.time, y), nan=0.0, posinf=0.0, neginf=0.0))
            specs.append(uplot.Series(label=run.label, stroke=_hex(run.color), width=1.5))
        if not lines:
            return
        self._plot_lines[i] = (specs, len(t))
        with self.plots_folder:
            self.plots[i] = self.server.gui.add_uplot(
                (t, *lines, *lines), self._plot_series(i, int(self.slider.value)), title=name, aspect=1.6,
                scales={"x": {"time": False}}, order=self.plot_pick[i].order + 0.5)

    def _plot_series(self, i: int, k: int) -> tuple:
        from viser import uplot

        specs, n = self._plot_lines[i]
        k = int(min(k, n - 1))
        markers = [uplot.Series(label="now", stroke=s["stroke"], width=0, points={"show": True, "size": 9, "filter": (k,)})
                   for s in specs]
        return (uplot.Series(label="t (s)"), *specs, *markers)

    def _move_markers(self, i: int, k: int) -> None:
        if self.plots[i] is not None and self._plot_lines[i] is not None:
            self.plots[i].series = self._plot_series(i, k)

    # frames ------------------------------------------------------------------
    def show_frame(self, k: int) -> None:
        """Pose every run's bodies at the time of frame k of the longest run; move overlays."""
        with self._lock:
            if not self.runs:
                return
            k = int(np.clip(k, 0, len(self.time) - 1))
            t = float(self.time[k])
            lines = [f"**t = {t:.2f} s**, frame {k} / {len(self.time) - 1}"]
            scene = self.server.scene
            for r, run in enumerate(self.runs):
                i = run.index_at(t)
                for b in range(1, run.model.nbody):
                    self.bodies[r][b].position = run.body_pos[i, b]
                    self.bodies[r][b].wxyz = run.body_quat[i, b]
                visible = self.bodies[r][1].visible
                if self.show_contacts.value and visible:
                    data = self._data.setdefault(r, mujoco.MjData(run.model))
                    points, forces = contacts(run.model, data, run.arrays, i)
                    if len(points):
                        w = 0.01 * run.size_m
                        self._put(scene.add_point_cloud(f"/overlay/r{r}/contacts", points, (230, 30, 30),
                                                        point_size=6 * w, point_shape="circle"))
                        scale = FORCE_ARROW_SIZES * run.size_m / max(run.weight_n, 1e-9)
                        seg = np.stack([points, points + scale * forces], axis=1)
                        self._put(scene.add_arrows(f"/overlay/r{r}/contact_forces", seg, (230, 30, 30),
                                                   shaft_radius=w, head_radius=2.5 * w, head_length=5 * w))
                    else:
                        self._drop(f"/overlay/r{r}/contacts", f"/overlay/r{r}/contact_forces")
                else:
                    self._drop(f"/overlay/r{r}/contacts", f"/overlay/r{r}/contact_forces")
                # the disturbance: P4's injected acceleration, or the wind at the vehicle
                dist, scale = run.arrays.get("truth/disturbance"), ACCEL_ARROW_PER_G * run.size_m / 9.81
                if dist is None:
                    dist, scale = run.arrays.get("truth/wind"), WIND_ARROW_PER_10MPS * run.size_m / 10.0
                if self.show_dist.value and visible and dist is not None:
                    com = run.vehicle_pos(i)
                    tip = com + scale * dist[i, :3]
                    width = 0.01 * run.size_m
                    self._put(scene.add_arrows(f"/overlay/r{r}/disturbance", np.stack([com, tip])[None],
                                               (120, 40, 200), shaft_radius=width, head_radius=2.5 * width,
                                               head_length=5 * width))
                else:
                    self._drop(f"/overlay/r{r}/disturbance")
                lines.append(f"{run.label}: t = {run.time[i]:.2f} s")
            self.readout.content = "  \n".join(lines)
            for p in range(len(self.plots)):
                self._move_markers(p, k)
            if self.follow.value:
                com = self.runs[0].vehicle_pos(self.runs[0].index_at(t))
                for client in self.server.get_clients().values():
                    cam = client.camera
                    offset = np.asarray(cam.position) - np.asarray(cam.look_at)
                    cam.look_at = com
                    cam.position = com + offset

    def _put(self, handle) -> None:
        """Keep a per-frame overlay node (adding one under the same name replaces it)."""
        self._overlays[handle.name] = handle

    def _drop(self, *names: str) -> None:
        for name in names:
            handle = self._overlays.pop(name, None)
            if handle is not None:
                handle.remove()

    def _start_following(self) -> None:
        """Follow mode starts close to the first run's vehicle, seen from its left side; the
        user's orbit then sets the offset kept from frame to frame."""
        if not (self.follow.value and self.runs):
            return
        run = self.runs[0]
        com = run.vehicle_pos(run.index_at(float(self.time[int(self.slider.value)])))
        for client in self.server.get_clients().values():
            client.camera.look_at = com
            client.camera.position = com + FOLLOW_OFFSET_M
        self.show_frame(int(self.slider.value))

    def _frame_camera(self) -> None:
        """Initial camera: the first run's flown path from the side, slightly above."""
        pos = self.runs[0].vehicle_pos()
        centre = 0.5 * (pos.min(axis=0) + pos.max(axis=0))
        span = max(float(np.ptp(pos, axis=0).max()), 0.5)
        eye = centre + np.array([0.2 * span, -1.3 * span, 0.4 * span])
        self.server.initial_camera.look_at = centre
        self.server.initial_camera.position = eye
        for client in self.server.get_clients().values():
            client.camera.look_at, client.camera.position = centre, eye

    # live --------------------------------------------------------------------
    def set_live(self, model: mujoco.MjModel, color: tuple[int, int, int] = PALETTE[0]) -> None:
        """Show ``model`` and pose it from ``live_update`` calls (``mjctl run --view``)."""
        with self._lock:
            qpos = model.qpos0[None].copy()
            pos, quat = body_poses(model, qpos)
            live = Run("live", "", {"time": np.zeros(1), "qpos": qpos}, {}, model, color, pos, quat)
            self._live = (live, mujoco.MjData(model), [0.0])
            self._tint = False
            self._add_world(model)
            self.bodies = [self._add_vehicle(0, live)]
            self.readout.content = "simulating..."

    def live_update(self, k: int, qpos: np.ndarray, min_interval_s: float = 1 / 30) -> None:
        """Pose the live model at ``qpos`` (throttled to ``min_interval_s`` of wall time)."""
        live, data, last = self._live
        now = time.perf_counter()
        if now - last[0] < min_interval_s:
            return
        last[0] = now
        data.qpos[:] = qpos
        mujoco.mj_kinematics(live.model, data)
        with self._lock:
            for b in range(1, live.model.nbody):
                self.bodies[0][b].position = data.xpos[b]
                self.bodies[0][b].wxyz = data.xquat[b]
            self.readout.content = f"simulating: control period {k}"

    # playback ----------------------------------------------------------------
    def tick(self, dt: float) -> None:
        """Advance playback by dt seconds of wall time (when 'play' is on)."""
        if not self.play.value or not self.runs:
            return
        t_now = float(self.time[int(self.slider.value)]) + float(self.speed.value) * dt
        if t_now > self.time[-1]:
            if not self.loop.value:
                self.play.value = False
                return
            t_now = float(self.time[0])
        self.slider.value = int(np.clip(np.searchsorted(self.time, t_now), 0, len(self.time) - 1))


def _hex(rgb: tuple[int, int, int]) -> str:
    return "#{:02x}{:02x}{:02x}".format(*rgb)


def resolve_paths(paths: list[str]) -> tuple[list[Path], Path | None]:
    """Trajectory files, or one study folder; ViewerError with the reason otherwise."""
    if not paths:
        raise ViewerError("expected trajectory files (.npz) or one study folder")
    ps = [Path(p) for p in paths]
    dirs = [p for p in ps if p.is_dir()]
    if dirs:
        if len(ps) > 1:
            raise ViewerError("give either trajectory files or one study folder, not both")
        if not study_index(dirs[0]):
            raise ViewerError(f"{dirs[0]}: not a study folder (no <controller>/trial_<seed>.npz inside)")
        return [], dirs[0]
    missing = [str(p) for p in ps if not p.is_file()]
    if missing:
        raise ViewerError(f"{missing[0]}: no such file")
    return ps, None


def check_host(host: str) -> bool:
    """True when ``host`` is a loopback address (the safe default)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def start(paths: list[str], host: str = "127.0.0.1", port: int = 8080, live_model_xml: str | None = None) -> Viewer:
    """Load the runs, start the server and return the viewer (the server runs in its thread).
    With ``live_model_xml`` and no paths, the viewer waits for ``live_update`` calls."""
    import viser

    files, study = resolve_paths(paths) if paths or live_model_xml is None else ([], None)
    runs = [load_run(p, PALETTE[i % len(PALETTE)]) for i, p in enumerate(files)]
    if not check_host(host):
        print(f"mjctl view: warning: serving on {host}, not loopback: anyone who can reach this machine "
              f"on port {port} can open the viewer", file=sys.stderr)
    server = viser.ViserServer(host=host, port=port, verbose=False)
    viewer = Viewer(server, runs=runs, study=study)
    if live_model_xml is not None and not runs:
        viewer.set_live(_compile(live_model_xml, "live run"))
    return viewer


def serve_forever(viewer: Viewer, fps: float = 30.0) -> None:
    """Run playback until interrupted (Ctrl-C)."""
    dt = 1.0 / fps
    try:
        while True:
            t0 = time.perf_counter()
            viewer.tick(dt)
            time.sleep(max(0.0, dt - (time.perf_counter() - t0)))
    except KeyboardInterrupt:
        pass
    finally:
        viewer.server.stop()

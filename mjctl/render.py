"""Offscreen video of trajectory files: ``mjctl render`` (EGL; Mesa llvmpipe without a GPU).

The trajectory's own MJCF (``meta["model_xml"]``) is compiled, so a file renders without the
source tree.  Frames are taken at ``fps`` from the recorded states (nearest sample at or
before each frame time), rendered from a named camera (the vehicle's tracking camera by
default), and written as H.264 MP4 (yuv420p, which ordinary players open) by imageio-ffmpeg's
bundled ffmpeg.  ``--compare`` renders several runs side by side with their controller names
burned in.  Where the run recorded the wind at the vehicle (``truth/wind``), a purple arrow
above its centre of mass shows it (one vehicle size per 10 m/s): the gust is visible.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from mjctl import trajectory

QUALITIES = ("fast", "full")


class RenderError(RuntimeError):
    """Rendering cannot proceed; the message says what to install or change, in one line."""


@dataclass
class _Run:
    label: str
    model: mujoco.MjModel
    data: mujoco.MjData
    time: np.ndarray
    qpos: np.ndarray
    wind: np.ndarray | None = None  # (K, 3) m/s world, the wind at the vehicle


def vehicle_body(model: mujoco.MjModel) -> int:
    """Id of the first body with a free joint (1 if there is none): the vehicle, not a ship on
    a slide joint or a wall."""
    for j in range(model.njnt):
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            return int(model.jnt_bodyid[j])
    return 1


def vehicle_size(model: mujoco.MjModel) -> float:
    """The vehicle's size, m: twice the largest reach of its geoms' bounding spheres from its frame."""
    b = vehicle_body(model)
    reach = [model.geom_rbound[g] + np.linalg.norm(model.geom_pos[g]) for g in range(model.ngeom)
             if model.geom_bodyid[g] == b]
    return 2.0 * float(max(reach, default=0.1))


WIND_ARROW_PER_10MPS = 1.0  # vehicle sizes


def _load(path: str | Path) -> _Run:
    arrays, meta = trajectory.load(path)
    xml = meta.get("model_xml")
    if not xml:
        raise RenderError(f"{path}: the trajectory carries no model (meta.model_xml); re-run it with this mjctl")
    model = mujoco.MjModel.from_xml_string(xml)
    label = f"{meta.get('controller', '?')}  seed {meta.get('seed', '?')}  {meta.get('status', '')}"
    return _Run(label, model, mujoco.MjData(model), arrays["time"], arrays["qpos"], arrays.get("truth/wind"))


def frame_indices(time: np.ndarray, fps: float) -> np.ndarray:
    """Sample index for each video frame: duration * fps frames, frame k at t0 + k / fps."""
    n = int(np.floor((time[-1] - time[0]) * fps + 1e-9))
    t = time[0] + np.arange(max(n, 1)) / fps
    return np.clip(np.searchsorted(time, t + 1e-12, side="right") - 1, 0, len(time) - 1)


class FrameRenderer:
    """Renders one run's states to RGB arrays (height, width, 3) uint8."""

    def __init__(self, run: _Run, width: int, height: int, camera: str, quality: str):
        if quality not in QUALITIES:
            raise RenderError(f"--quality {quality!r}: expected one of {', '.join(QUALITIES)}")
        names = [run.model.camera(i).name for i in range(run.model.ncam)]
        if camera not in names:
            raise RenderError(f"--camera {camera!r}: this model's cameras are {', '.join(names) or 'none'}")
        vis = run.model.vis.global_
        vis.offwidth, vis.offheight = max(vis.offwidth, width), max(vis.offheight, height)
        try:
            self.renderer = mujoco.Renderer(run.model, height=height, width=width)
        except Exception as exc:  # no EGL / GL stack
            raise RenderError(
                "offscreen OpenGL failed (" + f"{type(exc).__name__}: {exc}".splitlines()[0][:120] + "); install "
                "Debian's libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0 (make setup does), MUJOCO_GL=egl") from None
        self.run, self.camera, self.shadows = run, camera, quality == "full"
        self.vehicle, self.size = vehicle_body(run.model), vehicle_size(run.model)

    def render(self, qpos: np.ndarray, wind: np.ndarray | None = None) -> np.ndarray:
        """The frame at ``qpos``, with the ``wind`` (3,) m/s arrow at the vehicle if given."""
        d = self.run.data
        d.qpos[:] = qpos
        mujoco.mj_forward(self.run.model, d)
        self.renderer.update_scene(d, camera=self.camera)
        scene = self.renderer.scene
        if wind is not None and np.linalg.norm(wind) > 1e-6 and scene.ngeom < scene.maxgeom:
            base = d.xipos[self.vehicle] + np.array([0.0, 0.0, 0.4 * self.size])  # above it, not hidden by it
            tip = base + WIND_ARROW_PER_10MPS * self.size / 10.0 * np.asarray(wind, float)
            g = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.zeros(9),
                                np.array([0.55, 0.2, 0.85, 1.0], np.float32))
            mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_ARROW, 0.03 * self.size, base, tip)
            scene.ngeom += 1
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = self.shadows
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = self.shadows
        return self.renderer.render().copy()

    def close(self) -> None:
        self.renderer.close()


def _burn_label(img: np.ndarray, text: str) -> np.ndarray:
    from PIL import Image, ImageDraw

    im = Image.fromarray(img)
    draw = ImageDraw.Draw(im)
    draw.rectangle([0, 0, 8 + 7 * len(text), 18], fill=(0, 0, 0))
    draw.text((4, 3), text, fill=(255, 255, 255))
    return np.asarray(im)


def render_video(files: list[str | Path], out: str | Path, camera: str = "track", size: tuple[int, int] = (1280, 720),
                 fps: float = 30.0, quality: str = "fast", progress: bool = True) -> tuple[Path, int]:
    """Write an MP4 of one run, or several side by side; returns (path, frame count)."""
    import imageio.v2 as imageio

    width, height = size
    if width < 16 or height < 16 or fps <= 0:
        raise RenderError(f"--size {width}x{height} / --fps {fps}: expected at least 16x16 pixels and fps > 0")
    runs = [_load(f) for f in files]
    panel_w = (width // len(runs)) // 16 * 16  # H.264 wants sizes in multiples of 16
    height = height // 16 * 16
    renderers = [FrameRenderer(r, panel_w, height, camera, quality) for r in runs]
    indices = [frame_indices(r.time, fps) for r in runs]
    n_frames = max(len(i) for i in indices)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n_frames, desc="frames", leave=False)
    writer = imageio.get_writer(out, fps=fps, codec="libx264", quality=7, pixelformat="yuv420p", macro_block_size=16)
    try:
        for k in range(n_frames):
            panels = []
            for run, ren, idx in zip(runs, renderers, indices, strict=True):
                i = idx[min(k, len(idx) - 1)]
                img = ren.render(run.qpos[i], None if run.wind is None else run.wind[i])
                panels.append(_burn_label(img, run.label) if len(runs) > 1 else img)
            writer.append_data(np.concatenate(panels, axis=1))
            if bar is not None:
                bar.update(1)
    finally:
        writer.close()
        for ren in renderers:
            ren.close()
        if bar is not None:
            bar.close()
    return out, n_frames

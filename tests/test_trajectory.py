import io
import json
import zipfile

import numpy as np
import pytest

from mjctl import trajectory
from mjctl.trajectory import TrajectoryError


def _arrays(k=5):
    rng = np.random.default_rng(0)
    return {"time": np.arange(k) * 0.01, "qpos": rng.normal(size=(k, 7)), "qvel": rng.normal(size=(k, 6)),
            "ctrl": rng.normal(size=(k, 4)), "act": rng.normal(size=(k, 4)), "err/x": rng.normal(size=k),
            "diag/att_k_hat": rng.normal(size=(k, 3)), "truth/arm_contact": rng.normal(size=k) > 0}


def test_round_trip_keeps_every_channel_and_meta(tmp_path):
    arrays = _arrays()
    meta = {"task": "perch.case1", "controller": "asocc", "seed": 3, "status": "completed",
            "gains": {"wn": (1.0, 2.0)}, "model_xml": "<mujoco/>"}
    path = trajectory.save(tmp_path / "run", arrays, meta)
    assert path.suffix == ".npz"
    loaded, meta2 = trajectory.load(path)
    assert set(loaded) == set(arrays)
    for k in arrays:
        assert np.array_equal(loaded[k], arrays[k]) and loaded[k].dtype == arrays[k].dtype
    assert meta2["seed"] == 3 and meta2["gains"] == {"wn": [1.0, 2.0]} and meta2["schema_version"] == 1


def test_truncated_foreign_and_newer_files_are_rejected(tmp_path):
    good = trajectory.save(tmp_path / "good.npz", _arrays(), {"task": "t"})
    data = good.read_bytes()
    (tmp_path / "trunc.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(TrajectoryError, match="truncated or foreign"):
        trajectory.load(tmp_path / "trunc.npz")
    np.savez(tmp_path / "foreign.npz", a=np.zeros(3))
    with pytest.raises(TrajectoryError, match="not an mjctl trajectory"):
        trajectory.load(tmp_path / "foreign.npz")
    meta = {"schema": trajectory.SCHEMA, "schema_version": trajectory.SCHEMA_VERSION + 1}
    np.savez(tmp_path / "newer.npz", meta=np.frombuffer(json.dumps(meta).encode(), np.uint8), **_arrays())
    with pytest.raises(TrajectoryError, match="newer"):
        trajectory.load(tmp_path / "newer.npz")
    with pytest.raises(TrajectoryError, match="no such file"):
        trajectory.load(tmp_path / "missing.npz")


def test_pickled_object_arrays_are_never_loaded(tmp_path):
    buf = io.BytesIO()
    np.save(buf, np.array([{"evil": 1}], dtype=object), allow_pickle=True)
    with zipfile.ZipFile(tmp_path / "pickle.npz", "w") as z:
        z.writestr("meta.npy", buf.getvalue())
    with pytest.raises(TrajectoryError):
        trajectory.load(tmp_path / "pickle.npz")


def test_random_bytes_only_raise_trajectory_error(tmp_path):
    rng = np.random.default_rng(7)
    good = trajectory.save(tmp_path / "good.npz", _arrays(), {"task": "t"}).read_bytes()
    for i in range(60):
        if i % 2:
            blob = rng.integers(0, 256, rng.integers(0, 4000)).astype(np.uint8).tobytes()
        else:  # corrupt a real file in a few places
            b = bytearray(good)
            for pos in rng.integers(0, len(b), 8):
                b[pos] = rng.integers(0, 256)
            blob = bytes(b)
        p = tmp_path / f"fuzz{i}.npz"
        p.write_bytes(blob)
        try:
            trajectory.load(p)
        except TrajectoryError:
            pass

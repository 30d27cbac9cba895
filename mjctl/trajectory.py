"""The trajectory file: one run = one compressed ``.npz``, loaded without pickle.

Arrays: ``time`` (K,), ``qpos``, ``qvel``, ``ctrl``, ``act`` and named channel groups
``obs/...``, ``ref/...``, ``err/...``, ``cmd/...``, ``diag/...``, ``truth/...`` (first axis K,
the control-rate samples).  ``meta`` holds UTF-8 JSON: schema name and version, task,
controller, gains, seed, exit status, config, versions, the compiled scene's MJCF and the
SHA-256 of the asset files it came from, so the file replays without the source tree.
"""

from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path

import numpy as np

SCHEMA = "mjctl.trajectory"
SCHEMA_VERSION = 1
REQUIRED = ("time", "qpos", "qvel", "ctrl", "act")


class TrajectoryError(ValueError):
    """A file that is not a readable mjctl trajectory; the message says why in one line."""


def encode(arrays: dict[str, np.ndarray], meta: dict) -> bytes:
    """The bytes of a trajectory file holding ``arrays`` and ``meta`` (what ``save`` writes)."""
    missing = [k for k in REQUIRED if k not in arrays]
    if missing:
        raise TrajectoryError(f"cannot save a trajectory without {', '.join(missing)}")
    meta = {**meta, "schema": SCHEMA, "schema_version": SCHEMA_VERSION}
    payload = {k: np.asarray(v) for k, v in arrays.items()}
    payload["meta"] = np.frombuffer(json.dumps(meta, default=_json_default).encode(), dtype=np.uint8)
    buf = io.BytesIO()
    np.savez_compressed(buf, **payload)
    return buf.getvalue()


def save(path: str | Path, arrays: dict[str, np.ndarray], meta: dict) -> Path:
    """Write ``arrays`` and ``meta`` to ``path`` (``.npz`` appended if missing)."""
    return write_bytes(path, encode(arrays, meta))


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write encoded trajectory bytes to ``path`` atomically (``.npz`` appended if missing)."""
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_name(path.name + ".npz")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".part")
    tmp.write_bytes(data)
    tmp.replace(path)  # a crash mid-write never leaves a truncated file under the real name
    return path


def _json_default(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, tuple):
        return list(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def load(path: str | Path) -> tuple[dict[str, np.ndarray], dict]:
    """(arrays, meta) of a trajectory file; TrajectoryError names what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise TrajectoryError(f"{path}: no such file")
    try:
        with np.load(path, allow_pickle=False) as data:
            if "meta" not in data.files:
                raise TrajectoryError(f"{path}: not an mjctl trajectory (no meta record)")
            meta_bytes = data["meta"]
            arrays = {k: data[k] for k in data.files if k != "meta"}
    except TrajectoryError:
        raise
    except (zipfile.BadZipFile, EOFError, OSError, ValueError, KeyError, zipfile.LargeZipFile) as exc:
        raise TrajectoryError(f"{path}: not a readable .npz (truncated or foreign file: {exc})") from None
    except Exception as exc:  # zlib errors and the like from a corrupt member
        raise TrajectoryError(f"{path}: corrupt .npz member ({type(exc).__name__}: {exc})") from None
    try:
        meta = json.loads(bytes(meta_bytes.astype(np.uint8)).decode())
    except (ValueError, UnicodeDecodeError, TypeError):
        raise TrajectoryError(f"{path}: meta record is not UTF-8 JSON") from None
    if not isinstance(meta, dict) or meta.get("schema") != SCHEMA:
        raise TrajectoryError(f"{path}: not an mjctl trajectory (schema {meta.get('schema') if isinstance(meta, dict) else None!r})")
    version = meta.get("schema_version")
    if not isinstance(version, int) or version > SCHEMA_VERSION:
        raise TrajectoryError(f"{path}: schema version {version!r} is newer than this mjctl reads ({SCHEMA_VERSION}); upgrade mjctl")
    missing = [k for k in REQUIRED if k not in arrays]
    if missing:
        raise TrajectoryError(f"{path}: trajectory lacks {', '.join(missing)}")
    k = arrays["time"].shape[0]
    bad = [name for name, a in arrays.items() if a.ndim == 0 or a.shape[0] != k]
    if bad:
        raise TrajectoryError(f"{path}: channels {', '.join(bad[:3])} do not have {k} samples")
    return arrays, meta

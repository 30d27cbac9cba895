"""MJCF models and parameter files (Menagerie style: one folder per vehicle, scenes/)."""

import hashlib
import re
from pathlib import Path

ASSETS_DIR = Path(__file__).resolve().parent


def path(*parts: str) -> Path:
    """Absolute path of a file under the assets folder, e.g. ``path("scenes", "perch_wall.xml")``."""
    p = ASSETS_DIR.joinpath(*parts)
    if not p.exists():
        raise FileNotFoundError(f"no asset {'/'.join(parts)!r} under {ASSETS_DIR}")
    return p


def scene_files(*parts: str) -> list[Path]:
    """The scene file and every file it pulls in (``<include file=...>``, mesh, texture and
    hfield ``file=`` attributes), recursively, as absolute paths."""
    seen: list[Path] = []
    todo = [path(*parts)]
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.append(f)
        for ref in re.findall(r'\bfile="([^"]+)"', f.read_text()):
            child = (f.parent / ref).resolve()
            if child.exists():
                todo.append(child)
    return seen


def hashes(files: list[Path]) -> dict[str, str]:
    """SHA-256 of each file, keyed by its path relative to the assets folder."""
    return {str(f.relative_to(ASSETS_DIR)): hashlib.sha256(f.read_bytes()).hexdigest() for f in files}

"""MJCF models and parameter files (Menagerie style: one folder per vehicle, scenes/)."""

from pathlib import Path

ASSETS_DIR = Path(__file__).resolve().parent


def path(*parts: str) -> Path:
    """Absolute path of a file under the assets folder, e.g. ``path("scenes", "perch_wall.xml")``."""
    p = ASSETS_DIR.joinpath(*parts)
    if not p.exists():
        raise FileNotFoundError(f"no asset {'/'.join(parts)!r} under {ASSETS_DIR}")
    return p

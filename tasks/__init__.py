"""dm-control tasks, registered by name (``mjctl list tasks``), dm_control suite style."""

from .registry import TASKS, load  # noqa: F401

"""Task registry: ``load(name, seed, overrides)`` builds a dm-control Environment."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from mjctl.config import apply_overrides
from mjctl.registry import Registry

from . import perch

TASKS = Registry("task")


@dataclass(frozen=True)
class TaskEntry:
    """What a registered task is made of: its default config and how to build things."""

    name: str
    default_config: Callable[[], Any]
    scenario: type
    environment: Callable[..., Any]
    paper_metrics: dict | None = None  # {controller: {channel: (IAE, ISE, ITAE, MSE, RMSE)}}


def _register(name: str, default_config, scenario, environment, tags=(), paper=None):
    entry = TaskEntry(name, default_config, scenario, environment, paper)
    TASKS.add(name, tags=tags)(lambda: entry)


_register("perch.case1", perch.default_case1, perch.PerchScenario, perch.make_environment, ("P4", "perch"))
_register("perch.case2", perch.default_case2, perch.PerchScenario, perch.make_environment, ("P4", "perch"),
          paper=perch.PAPER_METRICS_P4)


def entry(name: str) -> TaskEntry:
    """The registered task ``name`` (unknown names list the known ones)."""
    return TASKS.get(name)()


def config(name: str, overrides: list[str] | tuple[str, ...] = ()) -> Any:
    """Default config of task ``name`` with ``--set`` overrides applied (validated)."""
    return apply_overrides(entry(name).default_config(), list(overrides))


def load(name: str, seed: int = 0, overrides: list[str] | tuple[str, ...] = ()):
    """dm-control Environment for task ``name``: episode i uses seed ``seed + i``."""
    return entry(name).environment(config(name, overrides), seed=seed)

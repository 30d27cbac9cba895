"""Task registry: ``load(name, seed, overrides)`` builds a dm-control Environment."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from mjctl.config import apply_overrides
from mjctl.registry import Registry

from . import carrier, carrier_report, perch

TASKS = Registry("task")


@dataclass(frozen=True)
class TaskEntry:
    """What a registered task is made of: its default config and how to build things."""

    name: str
    default_config: Callable[[], Any]
    scenario: type
    environment: Callable[..., Any]
    paper_metrics: dict | None = None  # {controller: {channel: the paper's table row}}
    report: Callable[..., str] | None = None  # (summary, records, paper) -> markdown; None: P4's tables
    figures: Callable[..., Any] | None = None  # (out_dir, summary, records) -> [png paths]; None: P4's


def _register(name: str, default_config, scenario, environment, tags=(), paper=None, report=None, figures=None):
    entry = TaskEntry(name, default_config, scenario, environment, paper, report, figures)
    TASKS.add(name, tags=tags)(lambda: entry)


_register("carrier.experiment1", carrier.default_experiment1, carrier.CarrierScenario, carrier.make_environment,
          ("P0", "carrier"), report=carrier_report.convergence_markdown, figures=carrier_report.experiment1_figures)
_register("carrier.experiment2", carrier.default_experiment2, carrier.CarrierScenario, carrier.make_environment,
          ("P0", "carrier"), paper=carrier.PAPER_TABLES_P0, report=carrier_report.tables_markdown,
          figures=carrier_report.experiment2_figures)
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

"""Configuration as frozen dataclasses, overridden with ``--set section.key=value``."""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

T = TypeVar("T")


class ConfigError(ValueError):
    """A bad ``--set`` override; the message names the key and what would be right."""


def check_rates(control_dt_s: float, physics_dt_s: float, force_dt_s: float) -> None:
    """The ``sim`` section's periods: control a whole multiple of physics, and the force
    models' period a whole multiple of physics that divides control (ConfigError otherwise)."""
    ratio = control_dt_s / physics_dt_s if physics_dt_s > 0 else 0.0
    if physics_dt_s <= 0 or abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise ConfigError("sim.control_dt_s must be a positive whole multiple of sim.physics_dt_s")
    every = force_dt_s / physics_dt_s
    if abs(every - round(every)) > 1e-9 or round(every) < 1 or round(ratio) % round(every):
        raise ConfigError(f"sim.force_dt_s={force_dt_s}: expected a whole multiple of sim.physics_dt_s "
                          f"that divides sim.control_dt_s={control_dt_s}")


def _known_keys(cfg: Any, prefix: str = "") -> list[str]:
    keys = []
    for f in dataclasses.fields(cfg):
        value = getattr(cfg, f.name)
        if dataclasses.is_dataclass(value):
            keys += _known_keys(value, f"{prefix}{f.name}.")
        else:
            keys.append(f"{prefix}{f.name}")
    return keys


def _parse(text: str, current: Any, key: str) -> Any:
    kind = type(current)
    try:
        if kind is bool:
            if text.lower() in ("1", "true", "yes", "on"):
                return True
            if text.lower() in ("0", "false", "no", "off"):
                return False
            raise ValueError
        if kind is tuple:
            return tuple(float(v) for v in text.strip("()[]").split(","))
        return kind(text)
    except ValueError:
        raise ConfigError(f"--set {key}={text}: expected a {kind.__name__}") from None


def apply_overrides(cfg: T, overrides: list[str] | tuple[str, ...]) -> T:
    """Return ``cfg`` with each ``"a.b=value"`` applied; unknown keys and bad values raise."""
    for item in overrides:
        if "=" not in item:
            raise ConfigError(f"--set {item!r}: expected section.key=value")
        key, text = item.split("=", 1)
        key = key.strip()
        parts = key.split(".")
        node = cfg
        for part in parts[:-1]:
            if not dataclasses.is_dataclass(node) or not hasattr(node, part):
                break
            node = getattr(node, part)
        leaf = parts[-1]
        if key not in _known_keys(cfg):
            raise ConfigError(f"unknown --set key {key!r}; known keys: {', '.join(_known_keys(cfg))}")
        value = _parse(text.strip(), getattr(node, leaf), key)
        cfg = _replace_path(cfg, parts, value)
    validate = getattr(cfg, "validate", None)
    if validate is not None:
        validate()
    return cfg


def _replace_path(cfg: Any, parts: list[str], value: Any) -> Any:
    if len(parts) == 1:
        return dataclasses.replace(cfg, **{parts[0]: value})
    child = getattr(cfg, parts[0])
    return dataclasses.replace(cfg, **{parts[0]: _replace_path(child, parts[1:], value)})


def to_dict(cfg: Any) -> dict[str, Any]:
    """Plain nested dict of a config (for trajectory metadata)."""
    return dataclasses.asdict(cfg)

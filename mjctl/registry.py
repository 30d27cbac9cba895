"""One registry class for tasks and controllers (dm_control ``TaggedTasks`` style)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


class UnknownNameError(KeyError):
    """A name that is not registered; the message lists the known ones."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class Registry:
    """Name -> factory, with tags.  ``@registry.add("name", tags=(...))`` registers a factory."""

    def __init__(self, kind: str):
        self.kind = kind
        self._items: dict[str, tuple[Callable[..., Any], tuple[str, ...]]] = {}

    def add(self, name: str, tags: tuple[str, ...] = ()) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
        def decorator(factory: Callable[..., Any]) -> Callable[..., Any]:
            if name in self._items:
                raise ValueError(f"{self.kind} {name!r} is registered twice")
            self._items[name] = (factory, tuple(tags))
            return factory

        return decorator

    def get(self, name: str) -> Callable[..., Any]:
        if name not in self._items:
            known = ", ".join(sorted(self._items)) or "none"
            raise UnknownNameError(f"unknown {self.kind} {name!r}; known {self.kind}s: {known}")
        return self._items[name][0]

    def names(self, tag: str | None = None) -> list[str]:
        return sorted(n for n, (_, tags) in self._items.items() if tag is None or tag in tags)

    def tags(self, name: str) -> tuple[str, ...]:
        self.get(name)
        return self._items[name][1]

    def __contains__(self, name: str) -> bool:
        return name in self._items

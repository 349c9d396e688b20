"""Settings structs of the imaging tools from keyword overrides: one way for all of them."""

from __future__ import annotations

from typing import Any, Mapping, Sequence, TypeVar

S = TypeVar("S")


def with_overrides(settings: S, fields: Sequence[str], overrides: Mapping[str, Any]) -> S:
    """``settings`` with ``overrides`` set by name (``None`` values ignored), then validated.

    Raises
    ------
    ValueError
        An unknown field, or a value out of range (the message names the field).
    """
    for name, value in overrides.items():
        if value is None:
            continue
        if name not in fields:
            raise ValueError(f"settings.{name} = {value!r}: unknown field (expected one of "
                             f"{', '.join(fields)})")
        setattr(settings, name, value)
    settings.validate()  # type: ignore[attr-defined]
    return settings

"""Settings structs of the imaging tools from keyword overrides: one way for all of them."""

from __future__ import annotations

from typing import Any, Mapping, Sequence, TypeVar

S = TypeVar("S")


def fields_of(cls: type) -> tuple[str, ...]:
    """The fields of a bound C++ settings struct, in the binding's (the struct's) order: its
    read-write properties. The struct is the one field list; Python does not restate it."""
    return tuple(name for name, attr in vars(cls).items()
                 if isinstance(attr, property) and attr.fset is not None)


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

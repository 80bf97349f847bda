"""The figures of a dynamic-model Result: none (the model is typeset, not plotted), so a
default run stays well under its time budget (matplotlib is not even imported)."""

from __future__ import annotations


def figures(ev) -> list:
    """No figures."""
    return []

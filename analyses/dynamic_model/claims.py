"""The official solution's statements about a described robot: none yet.

A description carries no printed solution; grading a described robot's M, c, g against a
pack's answer keys is issue 27's item 4.  The shape is kept so the analysis reads like
every other.
"""

from __future__ import annotations


def all_claims(ev) -> list:
    """No claims: a description has no official solution to judge."""
    return []

"""Desired trajectories with analytic first and second derivatives."""

from .base import Reference, ReferenceSample
from .paths import CircleReference, LineReference, SineReference, make_reference

paper_reference = SineReference

__all__ = ["Reference", "ReferenceSample", "SineReference", "CircleReference",
           "LineReference", "make_reference", "paper_reference"]

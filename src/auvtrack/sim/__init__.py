"""Closed-loop simulation."""

from .plant import Plant
from .result import Result
from .simulate import simulate

__all__ = ["Plant", "Result", "simulate"]

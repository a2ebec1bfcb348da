"""Closed-loop simulation."""

from .result import Result
from .simulate import simulate

__all__ = ["Result", "simulate"]

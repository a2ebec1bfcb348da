"""Plant models: parameters plus dynamics."""

from .model import Vehicle
from .paper import paper_auv

__all__ = ["Vehicle", "paper_auv"]

"""State observers."""

from .eso import ExtendedStateObserver, error_matrix, eso_update

__all__ = ["ExtendedStateObserver", "error_matrix", "eso_update"]

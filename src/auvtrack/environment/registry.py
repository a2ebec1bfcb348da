"""The force effects a plant kernel can be composed from, one line each (see :mod:`.effects`).

Their forces add up in this order into tau_env; their parameter blocks and input
columns follow the base plant's in this order.
"""

from __future__ import annotations

from . import disturbance, waves, wind

EFFECTS = (waves.EFFECT, disturbance.EFFECT, wind.EFFECT)
"""The registered force effects, in the order their forces add."""

__all__ = ["EFFECTS"]

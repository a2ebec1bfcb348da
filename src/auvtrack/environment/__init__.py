"""The vehicle's surroundings: ocean current, waves, user-given disturbance forces, further
registered force effects (:mod:`.registry`), actuator dynamics, and the plant (vehicle in
its environment)."""

from .current import OceanCurrent
from .disturbance import DisturbanceSeries
from .model import Environment
from .plant_model import PlantModel, plant_model
from .registry import EFFECTS
from .waves import Waves, jonswap

__all__ = [
    "OceanCurrent",
    "PlantModel",
    "plant_model",
    "DisturbanceSeries",
    "Environment",
    "Waves",
    "jonswap",
]

# The settings class of every registered effect, by its own name (e.g. ``Wind``): a new
# effect is exported by its registration line, not by an edit here.
for _effect in EFFECTS:
    globals()[_effect.kind.__name__] = _effect.kind
    if _effect.kind.__name__ not in __all__:
        __all__.append(_effect.kind.__name__)
del _effect

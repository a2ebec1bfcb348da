"""The vehicle's surroundings: ocean current, waves, user-given disturbance forces, wind,
actuator dynamics, and the plant (vehicle in its environment)."""

from .current import OceanCurrent
from .disturbance import DisturbanceSeries
from .model import Environment
from .plant_model import PlantModel, plant_model
from .waves import Waves, jonswap
from .wind import Wind

__all__ = [
    "OceanCurrent",
    "PlantModel",
    "plant_model",
    "DisturbanceSeries",
    "Environment",
    "Waves",
    "jonswap",
    "Wind",
]

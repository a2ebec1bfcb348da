"""What the controller measures (:mod:`.model`), when (:mod:`.schedule`), and the named
loop profiles built from it (:mod:`.profile`)."""

from .model import GROUPS, ChannelGroup, Measurement
from .profile import (
    BASIN,
    PROFILE_VALUES,
    PROFILES,
    REALISTIC,
    LoopProfile,
    loop_profile,
    realistic_actuators,
)
from .schedule import Schedule, schedule

__all__ = [
    "GROUPS",
    "ChannelGroup",
    "Measurement",
    "BASIN",
    "PROFILES",
    "PROFILE_VALUES",
    "REALISTIC",
    "LoopProfile",
    "loop_profile",
    "realistic_actuators",
    "Schedule",
    "schedule",
]

"""The published thruster layouts of the vehicle presets, by the preset's name.

Kept beside the layouts rather than in :mod:`auvtrack.vehicles.presets`: vehicles and
thrusters are independent parts (docs/design.md §1), and a vehicle preset stays the
box-limited plant of eq. (2) unless a config or a scenario gives it its thrusters.
"""

from __future__ import annotations

import math

from .._validation import ConfigError
from .layout import ThrusterLayout
from .thruster import Thruster

__all__ = ["LAYOUTS", "cybership2_layout", "layout", "otter_layout"]

OTTER_SOURCE = (
    "otter.py of github.com/cybergalactic/PythonVehicleSimulator, commit c717e07 (Fossen 2021)"
)
CS2_SOURCE = "SIMULINK/init/initCS2.m of github.com/cybergalactic/MSS, commit ba70f73 (Sveen 2003)"


def otter_layout() -> ThrusterLayout:
    """The Otter USV's two fixed propellers, from Fossen's ``otter.py`` (commit c717e07).

    * lever arms l1 = -y_pont, l2 = y_pont with y_pont = 0.395 m: the left (port)
      propeller at l_y = -0.395 m, the right (starboard) one at +0.395 m, both pushing
      ahead (alpha = 0). The file gives no x position; with alpha = 0 the column
      [1, 0, -l_y] does not depend on it (l_x = 0 here);
    * thrust curve k_pos = 0.02216 / 2 = 0.01108, k_neg = 0.01289 / 2 = 0.006445
      [N s^2] per propeller ("Positive/Negative Bollard, one propeller"), shaft speed n
      in rad/s;
    * limits: n_max = sqrt(0.5 * 24.4 g / k_pos), n_min = -sqrt(0.5 * 13.6 g / k_neg)
      (g = 9.81), i.e. 119.682 N ahead and 66.708 N astern per propeller;
    * shaft dynamics T_n = 0.1 s ("propeller time constants"), no rate limit.

    B = [[1, 1], [0, 0], [0.395, -0.395]]: rank 2, no sway force. Its :meth:`tau_max`
    is the Otter preset's [133.416, 0, 73.62405] (:func:`auvtrack.vehicles.otter`).
    """
    g = 9.81
    k_pos, k_neg = 0.02216 / 2, 0.01289 / 2
    ahead, astern = 0.5 * 24.4 * g, 0.5 * 13.6 * g
    common = dict(
        l_x=0.0,
        forward_limit=ahead,
        reverse_limit=astern,
        k_pos=k_pos,
        k_neg=k_neg,
        time_constant=0.1,
        source=OTTER_SOURCE,
    )
    return ThrusterLayout(
        (
            Thruster("port", l_y=-0.395, **common),  # type: ignore[arg-type]
            Thruster("starboard", l_y=0.395, **common),  # type: ignore[arg-type]
        ),
        name="Otter USV: two fixed propellers (Fossen 2021)",
    )


RUDDER_ANGLE_MAX = math.radians(35.0)
"""Largest rudder angle assumed for CyberShip II's rudders (the usual 35 deg; initCS2.m
gives none)."""


def cybership2_layout() -> ThrusterLayout:
    """CyberShip II's two main propellers, two rudders and bow thruster, from the MSS
    toolbox's ``initCS2.m`` (commit ba70f73), with the rudders as fixed lateral thrusters.

    Positions and curves as the file gives them (relative to the CG, which the preset
    puts x_g = 0.046 m ahead of the origin: that shift of the lever arms is neglected):

    * main propellers at (-0.54, -+0.075) m pushing ahead, k_Tp = 3.74e-3,
      k_Tn = 5.05e-3 [N s^2] (``k1Tp``, ``k1Tn``);
    * bow tunnel thruster at (0.465, 0) m, k_Tp = 1.84e-4, k_Tn = 1.88e-4 (``k3Tp``, ``k3Tn``);
    * rudders at (-0.595, -+0.075) m. The simplification is the file's own force
      allocation matrix T, whose rudder columns are [0, 1, R_x]: each rudder is a lateral
      force at the stern, here a force lag pointing to starboard.

    Not in the file, chosen and said so: the propellers' limit 1 N each way, so the surge
    box is the 2 N of the CyberShip II experiments (Wondergem et al. 2011, the preset's
    tau_max); each rudder's limit k_L,delta1 * delta_max * 1 N = 0.927 * 35 deg * 1 N =
    0.566 N (its lift coefficient ``k1Ldelta1`` at the usual 35 deg rudder limit on a
    propeller at its limit); the bow thruster 0.5 N each way; every state's time constant
    0.1 s (the Otter's T_n), no rate limit. The attainable box is then
    [2, 1.633, 1.056] (N, N, N m), against the preset's [2, 1.5, 1.5].
    """
    prop = dict(
        l_x=-0.54,
        forward_limit=1.0,
        reverse_limit=1.0,
        k_pos=3.74e-3,
        k_neg=5.05e-3,
        time_constant=0.1,
        source=CS2_SOURCE,
    )
    rudder_limit = 0.927 * RUDDER_ANGLE_MAX * 1.0
    rudder = dict(
        l_x=-0.595,
        alpha=math.pi / 2,
        forward_limit=rudder_limit,
        reverse_limit=rudder_limit,
        time_constant=0.1,
        source=CS2_SOURCE + "; the rudder as a lateral force (the file's matrix T)",
    )
    return ThrusterLayout(
        (
            Thruster("port_propeller", l_y=-0.075, **prop),  # type: ignore[arg-type]
            Thruster("starboard_propeller", l_y=0.075, **prop),  # type: ignore[arg-type]
            Thruster(
                "bow",
                l_x=0.465,
                l_y=0.0,
                kind="tunnel",
                forward_limit=0.5,
                reverse_limit=0.5,
                k_pos=1.84e-4,
                k_neg=1.88e-4,
                time_constant=0.1,
                source=CS2_SOURCE,
            ),
            Thruster("port_rudder", l_y=-0.075, **rudder),  # type: ignore[arg-type]
            Thruster("starboard_rudder", l_y=0.075, **rudder),  # type: ignore[arg-type]
        ),
        name="CyberShip II: two propellers, two rudders, a bow thruster (MSS initCS2.m)",
    )


LAYOUTS = {"otter": otter_layout, "cybership2": cybership2_layout}
"""The vehicle presets with a published layout, by the preset's name."""


def layout(name: str) -> ThrusterLayout:
    """The layout of vehicle preset ``name`` (one of :data:`LAYOUTS`), a fresh one."""
    if not isinstance(name, str) or name not in LAYOUTS:
        raise ConfigError(f"thrusters.preset: expected one of {list(LAYOUTS)}, got {name!r}")
    return LAYOUTS[name]()

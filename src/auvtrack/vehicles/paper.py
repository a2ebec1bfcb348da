"""The AUV of Section 4 of Li, Wang and Ma (2023)."""

from __future__ import annotations

import numpy as np

from .model import Vehicle

# Column order of the damping basis: [1, |u|, |v|, |r|, u^2, v^2, r^2]
# Column order of the disturbance basis:
# [1, u, v, r, u^2, v^2, r^2, u^3, v^3, r^3, sin u, sin v, sin r]


def paper_auv() -> Vehicle:
    """The paper's AUV (Section 4): eq. (1) with its parameters and d(nu).

    m11 = 25.8 kg, m22 = 24.6612 kg, m33 = 2.76 kg m^2;
    d11 = 0.7225 + 1.3274|u| + 5.8664 v^2,
    d22 = 0.8612 + 36.2823|v| + 8.05|r|,
    d23 = -0.1079 + 0.845|v| + 3.45|r|,
    d32 = -0.1052 - 5.0437|v| - 0.13|r|,
    d33 = 1.9 - 0.08|v| + 0.75|r|;
    d = [0, 0.01 u^2 + 0.5, -0.1 r^3 + sin(v)];
    tau_max = [80 N, 80 N, 5 N m] (eq. 2).
    """
    damping = np.zeros((3, 3, 7))
    damping[0, 0, [0, 1, 5]] = [0.7225, 1.3274, 5.8664]
    damping[1, 1, [0, 2, 3]] = [0.8612, 36.2823, 8.05]
    damping[1, 2, [0, 2, 3]] = [-0.1079, 0.845, 3.45]
    damping[2, 1, [0, 2, 3]] = [-0.1052, -5.0437, -0.13]
    damping[2, 2, [0, 2, 3]] = [1.9, -0.08, 0.75]
    disturbance = np.zeros((3, 13))
    disturbance[1, 0] = 0.5
    disturbance[1, 4] = 0.01
    disturbance[2, 9] = -0.1
    disturbance[2, 11] = 1.0
    return Vehicle(mass=[25.8, 24.6612, 2.76], damping=damping, disturbance=disturbance,
                   tau_max=[80.0, 80.0, 5.0], name="paper AUV (Li, Wang and Ma 2023)")

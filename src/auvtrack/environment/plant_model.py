"""The plant as the compiled loop sees it: a vehicle in its environment.

A :class:`PlantModel` bundles what :func:`~auvtrack.simulate` and
:class:`~auvtrack.Plant` need and nothing about how they integrate it:

* ``kernel``: the triple of compiled functions (load, rates, project) of
  :mod:`auvtrack.sim.integrators`, one signature for every plant;
* ``params``: one float64 vector, the packed vehicle first
  (:func:`auvtrack.vehicles.dynamics.pack`), then the environment's blocks;
* the state layout: ``x[0:3] = eta``, ``x[3:6] = nu``, then the plant's own states
  (here the current's speed), with their names and initial values;
* the exogenous inputs: a seeded series with one row per plant step (here the
  current's noise), drawn in time order by :meth:`PlantModel.inputs`.

With force effects (waves, a disturbance series, a wind, ...) or actuator dynamics (an
:class:`Environment`), the kernel is composed over the calm or current kernel
(:func:`.kernel.compose_kernel`): each effect's parameter block and input columns
follow the base's, and with actuator dynamics three actuator states follow the base
state; with a thruster layout (``Environment(actuators=ThrusterLayout(...))``) its r
thruster states do, and the saturated command is allocated to them inside the kernel.
The loop and the integrator stay as they are.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import ConfigError, scalar
from ..thrusters import ThrusterLayout
from ..vehicles import Vehicle
from ..vehicles.dynamics import CALM_WATER_KERNEL
from .current import CURRENT_KERNEL, CurrentNoise, OceanCurrent
from .kernel import A_INVT, ACTUATOR_STATES, compose_kernel
from .model import Environment

BASE_INPUTS = 1
"""Input columns of the base plant: the current's noise (a zero column in calm water)."""


class _NoInputs:
    """The input series of a plant without exogenous inputs: one row of zeros."""

    constant = True

    def take(self, n: int) -> np.ndarray:
        return np.zeros((1, 1))


class _ForcedInputs:
    """The base plant's input column, then the environment's rows, in time order."""

    constant = False

    def __init__(self, base, env_inputs):
        self.base, self.env, self.k = base, env_inputs, 0

    def take(self, n: int) -> np.ndarray:
        b = self.base.take(n)
        e = self.env.rows(self.k, n)
        self.k += n
        return np.concatenate([np.broadcast_to(b, (n, b.shape[1])), e], axis=1)


@dataclass(frozen=True)
class PlantModel:
    """Kernel, parameters, state layout and inputs of one plant (see the module docstring).

    Attributes
    ----------
    kernel : tuple
        (load, rates, project) numba dispatchers.
    params : ndarray
        The plant parameter vector.
    state_names : tuple of str
        Names of the state entries, ``("x", "y", "psi", "u", "v", "r", ...)``.
    extra_state : ndarray
        Initial values of the entries after nu.
    vehicle : Vehicle
    current : OceanCurrent or None
    time_step : float
        The RK4 step the inputs are scaled for [s].
    environment : Environment or None
    force_blocks : tuple of (Effect, int, int)
        Each active force effect with the offsets of its parameter block and of its
        first input column.
    actuator_block : int or None
        Offset of the actuators' parameter block (or of the thrusters' block), None
        without either.
    thrusters : ThrusterLayout or None
        The layout the saturated command is allocated to (its states follow the base
        state), None without one.
    """

    kernel: tuple
    params: np.ndarray
    state_names: tuple
    extra_state: np.ndarray
    vehicle: Vehicle
    current: OceanCurrent | None
    time_step: float
    environment: Environment | None = None
    force_blocks: tuple = ()
    actuator_block: int | None = None
    thrusters: ThrusterLayout | None = None

    @property
    def n_state(self) -> int:
        return len(self.state_names)

    def initial_state(self, eta, nu) -> np.ndarray:
        """The plant state at t = 0 from eta(0), nu(0) (3,) each."""
        return np.concatenate(
            [np.asarray(eta, dtype=np.float64), np.asarray(nu, dtype=np.float64), self.extra_state]
        )

    def inputs(self, seed):
        """A fresh stream of the exogenous inputs for ``seed``: ``take(n)`` gives the next
        n rows (n, n_w), or a single row when the inputs are constant."""
        base = (
            _NoInputs()
            if self.current is None
            else CurrentNoise(self.current, self.time_step, seed)
        )
        if self.environment is None:
            return base
        return _ForcedInputs(base, self.environment.inputs(self.time_step, seed))

    @property
    def n_inputs(self) -> int:
        """Columns of an input row: the current's one, then the environment's."""
        return BASE_INPUTS + sum(effect.inputs.size for effect, _, _ in self.force_blocks)

    def applied_index(self) -> tuple[int, int, int]:
        """Per channel, where the applied input is in the plant state (an actuator's state),
        or -1 where the saturated command of eq. (2) acts directly."""
        start = self.actuator_index
        if start is None or self.actuator_block is None or self.thrusters is not None:
            # thrusters apply B f(x), a sum over their states: no one state per channel
            return (-1, -1, -1)
        a = self.actuator_block + A_INVT
        lagged = self.params[a : a + 3] != 0.0
        return tuple(start + i if lagged[i] else -1 for i in range(3))  # type: ignore[return-value]

    def applied(self, x: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The applied input [N, N, N m] for plant state(s) ``x`` (..., n_state) and saturated
        command(s) ``tau`` (..., 3): the actuator states where they act, else ``tau``; with
        thrusters, B f of their states (f the allocated force of one without dynamics)."""
        if self.thrusters is not None:
            return self._thrust_applied(np.asarray(x, dtype=np.float64), tau)
        idx = self.applied_index()
        out = np.array(tau, dtype=np.float64, copy=True)
        for i, j in enumerate(idx):
            if j >= 0:
                out[..., i] = x[..., j]
        return out

    def _thrust_applied(self, x: np.ndarray, tau) -> np.ndarray:
        layout = self.thrusters
        assert layout is not None and self.actuator_index is not None
        start = self.actuator_index
        tau = np.asarray(tau, dtype=np.float64)
        _, produced, _ = layout.response(x[..., start : start + layout.r], tau)
        return layout.generalised(produced).reshape(tau.shape)

    def allocation(self, tau) -> tuple[np.ndarray, np.ndarray]:
        """The thruster forces (..., r) [N] the saturated command(s) ``tau`` (..., 3) are
        allocated to, and the force they cannot produce, tau - B f (..., 3) [N, N, N m]
        (:meth:`auvtrack.thrusters.ThrusterLayout.allocate`, the kernel's function)."""
        if self.thrusters is None:
            raise ValueError("allocation: this plant has no thrusters")
        return self.thrusters.allocate(tau)

    @property
    def actuator_index(self) -> int | None:
        """Index of the first actuator (or thruster) state, None without either."""
        if self.actuator_block is None:
            return None
        width = len(ACTUATOR_STATES) if self.thrusters is None else self.thrusters.r
        return self.n_state - width


def plant_model(
    vehicle: Vehicle,
    current: OceanCurrent | None = None,
    *,
    time_step: float,
    environment: Environment | None = None,
) -> PlantModel:
    """The plant of ``vehicle`` in ``current`` (None or a calm current: calm water).

    In calm water the kernel is the vehicle's eq. (1) alone, the paper's arithmetic;
    in a current it is :func:`~auvtrack.environment.current.current_rates` with the
    current's speed as a seventh state. An active ``environment`` (waves, disturbance
    series, a wind, actuator dynamics) is composed over either (:mod:`.kernel`).
    """
    if not isinstance(vehicle, Vehicle):
        raise ConfigError(f"vehicle: expected a Vehicle, got {type(vehicle).__name__}")
    if current is not None and not isinstance(current, OceanCurrent):
        raise ConfigError(
            f"current: expected an OceanCurrent or None, got {type(current).__name__}"
        )
    if environment is not None and not isinstance(environment, Environment):
        raise ConfigError(
            f"environment: expected an Environment or None, got {type(environment).__name__}"
        )
    time_step = scalar("time_step", time_step, positive=True)
    base = ("x", "y", "psi", "u", "v", "r")
    if current is None or current.calm:
        model = PlantModel(
            kernel=CALM_WATER_KERNEL,
            params=vehicle.params,
            state_names=base,
            extra_state=np.zeros(0),
            vehicle=vehicle,
            current=None,
            time_step=time_step,
        )
    else:
        params = np.concatenate([vehicle.params, current.params()])
        model = PlantModel(
            kernel=CURRENT_KERNEL,
            params=params,
            state_names=base + ("current_speed",),
            extra_state=np.array([current.speed]),
            vehicle=vehicle,
            current=current,
            time_step=time_step,
        )
    if environment is None or not environment.active:
        return model
    forces, act, _, _ = environment.layout(model.params.shape[0], BASE_INPUTS)
    blocks = tuple((effect, p, q) for effect, _, p, q in forces)
    layout = environment.thrusters
    own: tuple = ()  # the states after the base's: actuators' or thrusters'
    if act is not None:
        own = ACTUATOR_STATES if layout is None else layout.state_names
    return PlantModel(
        kernel=compose_kernel(model.kernel, blocks, act, 0 if layout is None else layout.r),
        params=environment.params(model.params, time_step),
        state_names=model.state_names + own,
        extra_state=np.concatenate([model.extra_state, np.zeros(len(own))]),
        vehicle=vehicle,
        current=model.current,
        time_step=time_step,
        environment=environment,
        force_blocks=blocks,
        actuator_block=act,
        thrusters=layout,
    )

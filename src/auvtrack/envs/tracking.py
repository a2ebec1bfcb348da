"""A Gymnasium environment: track a reference with the paper's AUV under saturation (eq. 2)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError as exc:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "auvtrack.envs.TrackingEnv needs Gymnasium, an optional dependency: "
        "pip install 'auvtrack[gym]'"
    ) from exc

from .._validation import ConfigError, array, scalar, steps, vector
from ..environment import Environment, OceanCurrent
from ..measurement import Measurement, Schedule
from ..references import Reference, SineReference
from ..sensors import SensorNoise
from ..sim.plant import PAPER_INITIAL_POSITION, Plant
from ..vehicles import Vehicle, paper_auv
from ._domain import EpisodeDraw, draw_of
from ._kernel import step_outcome
from ._measured import episode_schedule, loop_settings, sensor_rows, with_actuators
from .observation import OBS_NAMES, _wrap, tracking_features, tracking_observation  # noqa: F401

if TYPE_CHECKING:
    from matplotlib.figure import Figure

REWARDS = ("bounded", "quadratic")
"""Reward shapes of :class:`TrackingEnv` (see its Reward section)."""
ACTION_LIMIT = 1.0e6
"""Largest |action| accepted; beyond it an action is an agent's bug, not saturation."""
MAX_EPISODE_STEPS = 10**8
"""Most steps in an episode: the reference is evaluated once per step up front."""


class TrackingEnv(gym.Env):
    """Trajectory tracking with the AUV of Li, Wang and Ma (2023), eq. (1) and (2).

    Description
    -----------
    The agent is the controller: every ``control_period`` it chooses the
    surge force, sway force and yaw moment of the 3-DOF vehicle of eq. (1)
    (the paper's AUV by default, disturbance d(nu) included), which must follow
    a reference eta_d(t) (the paper's ``[t, 4 sin(t/7), atan(4/7 cos(t/7))]`` by
    default; any :class:`auvtrack.references.Reference`). The command is held
    and the plant integrated with RK4 at ``time_step`` underneath
    (:class:`auvtrack.Plant`), with the saturation of eq. (2) in between.

    Observation / State
    -------------------
    ``Box(-inf, inf, (12,), float32)``, from the measured eta, nu and the
    reference at the current time, all in the body frame of the vehicle,
    R = R(psi) of eq. (1) (:func:`auvtrack.controllers.observation.observe`, the
    function the ``mlp`` controller calls in :func:`auvtrack.simulate`):

    ====  =========  ====================================================  ========
    idx   name       meaning                                               unit
    ====  =========  ====================================================  ========
    0-1   ex_b, ey_b position error R^T ([x, y] - [x_d, y_d])              m
    2     epsi       heading error psi - psi_d, wrapped to [-pi, pi)       rad
    3-5   eu, ev, er error derivative in the body frame,                    m/s, rad/s
                     R^T (eta_dot - eta_d_dot) = nu - nu_d
    6-8   u, v, r    body velocity nu                                      m/s, rad/s
    9-11  u_d, ...   reference velocity feed-forward nu_d = R^T eta_d_dot  m/s, rad/s
    ====  =========  ====================================================  ========

    The position error is rotated into the body frame (its norm is the
    inertial one) because the action acts there: a PD policy needs nothing
    else. The full state is in ``info`` and in :attr:`plant`.

    Measured is what a controller sees in :func:`auvtrack.simulate` at that
    sample: the true state without a ``measurement`` model, else per channel
    group (pose, velocity) the latest sample available and not lost (each
    group's rate, delay, noise, dropouts and outages,
    :mod:`auvtrack.measurement`), held between samples; then the
    ``sensor_noise`` of Remark 6 on top. The measurement's noise and dropouts
    are drawn from the episode's seed (:attr:`episode_seed`) exactly as
    ``simulate`` draws them from a scenario's ``seed``.

    Action (inputs)
    ---------------
    ``Box(-1, 1, (3,), float32)``: normalised force a. The commanded input is
    ``tau_cmd = a * tau_max`` [N, N, N m] (surge, sway, yaw); eq. (2) clips the
    applied ``tau`` to ``tau_max`` (default the vehicle's [80, 80, 5]), so an
    action outside [-1, 1] saturates exactly as a real thruster would. An
    action of another shape, of booleans, with NaN or inf, or beyond
    ``ACTION_LIMIT`` (1e6) in size is refused (:class:`~auvtrack.ConfigError`,
    a ``ValueError``) before the plant moves.

    Reward
    ------
    After each step, from the true state at the new time (not the measured one:
    no noise, delay or dropout), with the
    tracking cost::

        c = position_weight * (ex_b^2 + ey_b^2) + heading_weight * epsi^2
            + velocity_weight * (eu^2 + ev^2 + er^2)

    and the applied (saturated) tau. Defaults 1.0 [1/m^2], 1.0 [1/rad^2],
    0.1 [s^2/m^2], control_weight 0.01. Two shapes (``reward``):

    ``"bounded"`` (default), made for learning::

        r = exp(-c) - control_weight * ||tau / tau_max||^2

    Each step earns at most 1 (on the reference) and at least
    ``-3 control_weight``, so an episode's return lies in [-0.03 n, n] for n
    steps and no single bad state swamps the rest. On termination
    ``termination_penalty`` is subtracted once; by default it is
    ``3 control_weight`` times the steps left, the most the agent could have
    saved by not acting, so leaving early never pays (the rewards it gives up
    are non-negative otherwise).

    ``"quadratic"``: ``r = -(c + control_weight * ||tau / tau_max||^2)``, with a
    default termination penalty of ``position_weight * max_position_error^2``
    times the steps left (the least the agent would pay by staying at the
    bound). This was the default before; its penalty (about 225 per remaining
    step) swamps the tracking cost early in training, so PPO barely moves.

    Starting state
    --------------
    eta(0) = ``initial_position`` (default the paper's [-2 m, 5 m, -pi/8]),
    nu(0) = ``initial_velocity`` (default 0), t = 0. With
    ``randomize_start=True`` a uniform offset in ``[-start_offset, start_offset]``
    (default [2 m, 2 m, pi/8]) drawn from the env's seeded ``np_random`` is
    added to eta(0). ``reset(options={"initial_position": ..., "initial_velocity":
    ...})`` overrides them for one episode.

    Each reset also draws the episode's seed from ``np_random``, kept as
    :attr:`episode_seed`: it seeds the episode's measurement (noise, dropouts),
    Remark 6 noise and random plant inputs (current, waves). A
    :class:`~auvtrack.Scenario` with that ``seed`` (and the episode's start and
    plant) draws the same measurement and plant inputs in :func:`auvtrack.simulate`
    (``tests/test_envs_measurement.py``).

    Plant
    -----
    The vehicle of eq. (1) in an optional ``current`` and ``environment`` (waves,
    disturbance series, actuator dynamics), as :func:`auvtrack.simulate` runs it
    (:class:`auvtrack.Plant`); their random inputs are seeded per episode from
    ``np_random``. With ``domain`` (domain randomisation, :mod:`auvtrack.envs._domain`)
    every reset asks ``domain(index)`` for the episode's :class:`EpisodeDraw` (vehicle,
    current, environment, start) with ``index = sample_offset + sample_stride * e`` for
    the e-th episode since the last seeded reset.

    Episode end
    -----------
    Terminated when the position error ||[x - x_d, y - y_d]|| exceeds
    ``max_position_error`` (default 15 m; the paper's start is 5.4 m away) or
    the state stops being finite. Truncated when t reaches ``duration``
    (default 90 s, i.e. 1800 steps of 0.05 s).

    Arguments
    ---------
    reference : Reference, optional
        Desired trajectory; default :class:`auvtrack.references.SineReference` (the paper's).
    vehicle : Vehicle, optional
        Default :func:`auvtrack.vehicles.paper_auv`.
    duration : float
        Episode length [s]; default 90.
    control_period : float
        Time between actions [s]; a multiple of ``time_step``; default 0.05.
    time_step : float
        RK4 step of the plant [s]; default 0.001.
    initial_position, initial_velocity : (3,)
        Start state; defaults the paper's.
    randomize_start : bool
        Add a random offset to ``initial_position`` at every reset; default False.
    start_offset : (3,)
        Half-widths of that offset [m, m, rad]; default (2, 2, pi/8).
    tau_max : (3,), optional
        Limits of eq. (2) and the action scale [N, N, N m]; default the vehicle's.
    sensor_noise : SensorNoise or bool, optional
        Noise on the observation (True: Remark 6, 50 < t < 55 s); default None.
    measurement : Measurement or dict, optional
        What the policy measures (:class:`auvtrack.measurement.Measurement`, or a dict
        of its ``pose`` and ``velocity`` groups, the config's ``[measurement.pose]``,
        ``[measurement.velocity]``); default None, the true state.
    loop_profile : {"ideal", "realistic", "basin"}
        The config's ``[loop] profile``: ``"realistic"`` or ``"basin"`` fills
        ``measurement`` when it is None and the actuator dynamics of an environment (the
        nominal one and each drawn one) that has none, with the cited values of
        :mod:`auvtrack.measurement.profile`; its 20 Hz controller is the default
        ``control_period``. Default "ideal".
    current : OceanCurrent, optional
        Ocean current; default None (calm water).
    environment : Environment, optional
        Waves, disturbance series, actuator dynamics; default None.
    domain : callable, optional
        ``domain(index) -> EpisodeDraw``, called at every reset (see Plant); default None.
    sample_offset, sample_stride : int
        The domain's sample index of episode e is ``sample_offset + sample_stride * e``;
        defaults 0 and 1 (a :class:`~auvtrack.envs.TrackingVectorEnv` of N gives its
        sub-environment i offset i and stride N).
    max_position_error : float
        Termination bound [m]; default 15.
    position_weight, heading_weight, velocity_weight, control_weight : float
        Reward weights, non-negative; defaults 1.0, 1.0, 0.1, 0.01.
    termination_penalty : float, optional
        Subtracted once on termination; default None (see Reward).
    reward : {"bounded", "quadratic"}
        Shape of the reward (see Reward); default "bounded".
    render_mode : {None, "rgb_array"}
        "rgb_array" renders the reference and the path so far, (240, 320, 3) uint8.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        *,
        reference: Reference | None = None,
        vehicle: Vehicle | None = None,
        duration: float = 90.0,
        control_period: float = 0.05,
        time_step: float = 0.001,
        initial_position=PAPER_INITIAL_POSITION,
        initial_velocity=(0.0, 0.0, 0.0),
        randomize_start: bool = False,
        start_offset=(2.0, 2.0, math.pi / 8),
        tau_max=None,
        sensor_noise: SensorNoise | bool | None = None,
        current: OceanCurrent | None = None,
        environment: Environment | None = None,
        measurement: Measurement | dict | None = None,
        loop_profile: str = "ideal",
        domain=None,
        sample_offset: int = 0,
        sample_stride: int = 1,
        max_position_error: float = 15.0,
        position_weight: float = 1.0,
        heading_weight: float = 1.0,
        velocity_weight: float = 0.1,
        control_weight: float = 0.01,
        termination_penalty: float | None = None,
        reward: str = "bounded",
        render_mode: str | None = None,
    ):
        reference = SineReference() if reference is None else reference
        if not isinstance(reference, Reference):
            raise ConfigError(f"reference: expected a Reference, got {type(reference).__name__}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        if not isinstance(randomize_start, bool):
            raise ConfigError(f"randomize_start: expected true or false, got {randomize_start!r}")
        if sensor_noise is True:
            sensor_noise = SensorNoise()
        elif sensor_noise is False:
            sensor_noise = None
        if domain is not None and not callable(domain):
            raise ConfigError(
                f"domain: expected a callable index -> EpisodeDraw, got {type(domain).__name__}"
            )
        for name, value, low in (
            ("sample_offset", sample_offset, 0),
            ("sample_stride", sample_stride, 1),
        ):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ConfigError(f"{name}: expected an integer >= {low}, got {value!r}")
        vehicle = vehicle if vehicle is not None else paper_auv()
        if not isinstance(vehicle, Vehicle):
            raise ConfigError(f"vehicle: expected a Vehicle, got {type(vehicle).__name__}")
        self.measurement, self._profile_actuators = loop_settings(
            measurement, loop_profile, vehicle, environment
        )
        self.loop_profile = loop_profile
        environment = with_actuators(environment, self._profile_actuators)
        self.plant = Plant(
            vehicle,
            time_step=time_step,
            initial_position=initial_position,
            initial_velocity=initial_velocity,
            tau_max=tau_max,
            sensor_noise=sensor_noise,
            current=current,
            environment=environment,
        )
        self._nominal = self.plant
        self.domain = domain
        self.sample_offset = int(sample_offset)
        self.sample_stride = int(sample_stride)
        self._episode = 0
        self.reference = reference
        self.control_period = scalar("control_period", control_period, positive=True)
        self._substeps = steps("control_period", self.control_period, self.plant.time_step)
        self.duration = scalar("duration", duration, positive=True)
        self.n_steps = steps(
            "duration",
            self.duration,
            self.control_period,
            step_name="control_period",
            max_steps=MAX_EPISODE_STEPS,
        )
        if self.measurement is not None:
            self.measurement.check(self.duration, self.plant.time_step)
        self.randomize_start = randomize_start
        self.start_offset = vector("start_offset", start_offset, 3, nonnegative=True)
        self.max_position_error = scalar("max_position_error", max_position_error, positive=True)
        self.position_weight = scalar("position_weight", position_weight, nonnegative=True)
        self.heading_weight = scalar("heading_weight", heading_weight, nonnegative=True)
        self.velocity_weight = scalar("velocity_weight", velocity_weight, nonnegative=True)
        self.control_weight = scalar("control_weight", control_weight, nonnegative=True)
        self.termination_penalty = (
            None
            if termination_penalty is None
            else scalar("termination_penalty", termination_penalty, nonnegative=True)
        )
        if reward not in REWARDS:
            raise ConfigError(f"reward: expected one of {list(REWARDS)}, got {reward!r}")
        self.reward = reward
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.control_period}
        self.tau_max = self.plant.tau_max

        t_grid = np.arange(self.n_steps + 1) * (self._substeps * self.plant.time_step)
        self._ref = reference.evaluate(t_grid).stacked()  # (n + 1, 9)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(12,), dtype=np.float32)
        self._k = 0
        self.episode_seed: int | None = None
        self._sched: Schedule | None = None
        self._path: list[tuple[float, float]] = []
        self._fig: Figure | None = None  # the rgb_array canvas, made on the first render

    # --- helpers ---------------------------------------------------------
    def _features(self, eta, nu):
        """Body-frame errors of the docstring's table: (e_b (3,), e_dot_b (3,), nu_d (3,))."""
        return tracking_features(eta, nu, self._ref[self._k])

    def _observation(self) -> np.ndarray:
        if self._sched is None:
            eta_m, nu_m = self.plant.measure()
        else:
            # the compiled loop's sum: (state of the source step + its sample's noise)
            # + the Remark 6 noise (zeros without), in that order
            c = self._k
            sp, sv = self._sched.src[c]
            noise = self._sensor_rows[c] if self._sensor_rows is not None else np.zeros(6)
            eta_m = (self._seen[int(sp)][0:3] + self._sched.noise[c, 0:3]) + noise[0:3]
            nu_m = (self._seen[int(sv)][3:6] + self._sched.noise[c, 3:6]) + noise[3:6]
        return tracking_observation(eta_m, nu_m, self._ref[self._k])

    def _start_measurement(self, seed: int) -> None:
        """The episode's measurement schedule (and Remark 6 rows) from its ``seed``, and the
        states kept for it: the plant steps its samples show (:mod:`._measured`)."""
        if self.measurement is None:
            self._sched = None
            return
        self._sched = episode_schedule(
            self.measurement, self.n_steps, self._substeps, self.plant.time_step, seed
        )
        self._needed = np.unique(self._sched.src)
        sn = self.plant.sensor_noise
        self._sensor_rows = (
            None
            if sn is None
            else sensor_rows(sn, seed, self.n_steps + 1, self._substeps, self.plant.time_step)
        )
        self._seen = {0: self.plant.state[0:6]}

    def _advance(self, tau_cmd) -> None:
        """One control period with ``tau_cmd`` held; with a measurement model, stopped at
        each plant step a sample shows to keep its state (the same RK4 steps: a period
        split in parts integrates bit for bit as in one)."""
        if self._sched is None:
            self.plant.step(tau_cmd, self.control_period)
            return
        h = self.plant.time_step
        start = self._k * self._substeps
        end = start + self._substeps
        needed = self._needed
        lo = int(np.searchsorted(needed, start, side="right"))
        hi = int(np.searchsorted(needed, end, side="left"))
        at = start
        for s in needed[lo:hi].tolist():
            self.plant.step(tau_cmd, (s - at) * h)
            self._seen[s] = self.plant.state[0:6]
            at = s
        self.plant.step(tau_cmd, (end - at) * h)
        self._seen[end] = self.plant.state[0:6]

    def _info(self) -> dict:
        eta = self.plant.eta
        ref = self._ref[self._k]
        return {
            "t": self.plant.t,
            "eta": eta,
            "nu": self.plant.nu,
            "eta_d": ref[0:3].copy(),
            "tau": self.plant.tau,
            "position_error": _distance(eta[0] - ref[0], eta[1] - ref[1]),
            "heading_error": float(_wrap(eta[2] - ref[2])),
        }

    def next_draw(self) -> EpisodeDraw | None:
        """The domain's draw of the next episode (and count it), None without a domain."""
        if self.domain is None:
            return None
        draw = draw_of(self.domain, self.sample_offset, self.sample_stride, self._episode)
        self._episode += 1
        return draw

    def episode_parts(self, draw: EpisodeDraw) -> EpisodeDraw:
        """``draw`` with the environment's own vehicle, current, environment and start
        where it leaves them None."""
        base = self._nominal
        return EpisodeDraw(
            vehicle=base.vehicle if draw.vehicle is None else draw.vehicle,
            current=base.current if draw.current is None else draw.current,
            environment=(
                base.environment
                if draw.environment is None
                else with_actuators(draw.environment, self._profile_actuators)
            ),
            initial_position=(
                base.initial_position
                if draw.initial_position is None
                else array("initial_position", draw.initial_position, (3,))
            ),
            initial_velocity=(
                base.initial_velocity
                if draw.initial_velocity is None
                else array("initial_velocity", draw.initial_velocity, (3,))
            ),
        )

    def plant_for(self, draw: EpisodeDraw | None) -> Plant:
        """The plant of an episode with ``draw`` (the nominal one without a draw); the
        action scale ``tau_max`` and the sensor noise stay the environment's."""
        if draw is None:
            return self._nominal
        parts = self.episode_parts(draw)
        return Plant(
            parts.vehicle,
            time_step=self._nominal.time_step,
            initial_position=parts.initial_position,
            initial_velocity=parts.initial_velocity,
            tau_max=self.tau_max,
            sensor_noise=self._nominal.sensor_noise,
            current=parts.current,
            environment=parts.environment,
        )

    def episode_start(
        self, rng, given, initial_position, initial_velocity
    ) -> tuple[np.ndarray, np.ndarray, int]:
        """(eta0, nu0, seed of the episode's noise and inputs) drawn from ``rng``: the
        plant's initial state unless the reset options give one (:func:`start_options`),
        plus the ``randomize_start`` offset."""
        eta_given, nu_given = given
        eta0 = initial_position.copy() if eta_given is None else eta_given
        nu0 = initial_velocity if nu_given is None else nu_given
        if self.randomize_start:
            eta0 = eta0 + rng.uniform(-self.start_offset, self.start_offset)
        return eta0, nu0, int(rng.integers(0, 2**63 - 1))

    # --- Gymnasium API ---------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None and (
            isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0
        ):  # gymnasium's own check raises its error.Error, not one naming the argument
            raise ConfigError(f"seed: expected a non-negative integer or None, got {seed!r}")
        super().reset(seed=seed)
        given = start_options(options)
        if seed is not None:
            self._episode = 0
        self.plant = self.plant_for(self.next_draw())
        eta0, nu0, noise_seed = self.episode_start(
            self.np_random, given, self.plant.initial_position, self.plant.initial_velocity
        )
        self.plant.reset(eta0, nu0, seed=noise_seed)
        self.episode_seed = noise_seed
        self._k = 0
        self._start_measurement(noise_seed)
        self._done = False
        self._path = [(float(eta0[0]), float(eta0[1]))]
        return self._observation(), self._info()

    def step(self, action):
        if getattr(self, "_done", True):
            raise RuntimeError(
                "step() after the episode ended (or before reset()): call reset() first"
            )
        a = array("action", action, (3,))
        if np.abs(a).max() > ACTION_LIMIT:
            raise ConfigError(
                f"action: entries must lie within +-{ACTION_LIMIT:g} (the action "
                f"space is [-1, 1]; larger entries saturate), got {a.tolist()}"
            )
        self._advance(a * self.tau_max)
        self._k += 1
        eta, nu = self.plant.eta, self.plant.nu
        self._path.append((float(eta[0]), float(eta[1])))
        finite = bool(np.all(np.isfinite(eta)) and np.all(np.isfinite(nu)))
        e_b, e_dot, _ = self._features(eta, nu)
        # a DOF without actuator (tau_max 0, the Otter's sway) has no control effort, not 0/0
        u = np.divide(self.plant.tau, self.tau_max, out=np.zeros(3), where=self.tau_max > 0)
        # the one reward of both environments (auvtrack.envs._kernel), so they agree to the bit
        reward, terminated = step_outcome(
            float(e_b[0]),
            float(e_b[1]),
            float(e_b[2]),
            float(e_dot[0]),
            float(e_dot[1]),
            float(e_dot[2]),
            float(u[0]),
            float(u[1]),
            float(u[2]),
            finite,
            self.n_steps - self._k,
            self.position_weight,
            self.heading_weight,
            self.velocity_weight,
            self.control_weight,
            self.reward == "bounded",
            -1.0 if self.termination_penalty is None else self.termination_penalty,
            self.max_position_error,
        )
        truncated = (not terminated) and self._k >= self.n_steps
        self._done = terminated or truncated
        return self._observation(), float(reward), terminated, truncated, self._info()

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        # deferred: matplotlib is slow to import and only rendering needs it
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure  # deferred: as above

        if self._fig is None:
            self._fig = Figure(figsize=(4, 3), dpi=80)
            FigureCanvasAgg(self._fig)
        fig = self._fig
        fig.clear()
        ax = fig.add_subplot(1, 1, 1)
        ax.plot(self._ref[:, 0], self._ref[:, 1], "k--", lw=1, label="reference")
        path = np.array(self._path) if self._path else np.zeros((0, 2))
        ax.plot(path[:, 0], path[:, 1], "C0", lw=1.5, label="AUV")
        if len(path):
            eta = self.plant.eta
            ax.plot(*path[-1], "C0o", ms=4)
            ax.plot(self._ref[self._k, 0], self._ref[self._k, 1], "kx", ms=5)
            ax.arrow(
                eta[0],
                eta[1],
                math.cos(eta[2]),
                math.sin(eta[2]),
                color="C3",
                width=0.05,
                head_width=0.4,
            )
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"t = {self.plant.t:.2f} s", fontsize=9)
        ax.legend(loc="upper right", fontsize=7)
        fig.tight_layout()
        canvas = fig.canvas
        assert isinstance(canvas, FigureCanvasAgg)  # attached when the figure was made
        canvas.draw()
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    def close(self):
        self._fig = None


def start_options(options: dict | None) -> tuple[np.ndarray | None, np.ndarray | None]:
    """The (initial_position, initial_velocity) that reset ``options`` give (None: not
    given), checked before anything of the episode is drawn."""
    options = dict(options or {})
    unknown = set(options) - {"initial_position", "initial_velocity"}
    if unknown:
        raise ConfigError(
            f"options: unknown keys {sorted(unknown)}; expected "
            f"'initial_position', 'initial_velocity'"
        )
    eta = (
        array("options.initial_position", options["initial_position"], (3,))
        if "initial_position" in options
        else None
    )
    nu = (
        array("options.initial_velocity", options["initial_velocity"], (3,))
        if "initial_velocity" in options
        else None
    )
    return eta, nu


def _distance(dx: float, dy: float) -> float:
    """sqrt(dx^2 + dy^2): the compiled vector environment's arithmetic (numba's hypot rounds
    differently from Python's), so both report the same position error."""
    return math.sqrt(dx * dx + dy * dy)

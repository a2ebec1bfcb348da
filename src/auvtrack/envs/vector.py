"""N tracking environments stepped in one compiled call: a Gymnasium ``VectorEnv``."""

from __future__ import annotations

import numpy as np

try:
    import gymnasium as gym
    from gymnasium.utils import seeding
    from gymnasium.vector import AutoresetMode
    from gymnasium.vector.utils import batch_space
except ImportError as exc:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "auvtrack.envs.TrackingVectorEnv needs Gymnasium, an optional dependency: "
        "pip install 'auvtrack[gym]'"
    ) from exc

from .._layout import Fields
from .._validation import ConfigError
from ..environment import plant_model
from ..sim.prepare import plant_bundle
from ._domain import EpisodeDraw, draw_of
from ._kernel import compiled_step, load_actions, observe_all
from ._measured import episode_schedule, sensor_rows
from .tracking import ACTION_LIMIT, TrackingEnv, start_options

__all__ = ["TrackingVectorEnv", "INFO_FIELDS"]

INFO_FIELDS = Fields(
    ("t", 1),
    ("eta", 3),
    ("nu", 3),
    ("eta_d", 3),
    ("tau", 3),
    ("position_error", 1),
    ("heading_error", 1),
)
"""The columns of the info rows the compiled step writes, one key of ``info`` each."""
_INFO_SLICES = tuple(
    (name, INFO_FIELDS.at(name) if INFO_FIELDS.width(name) == 1 else INFO_FIELDS.slice(name))
    for name in INFO_FIELDS.names()
)
MAX_NOISE_BYTES = 2**30
"""Most memory for the sensor-noise and measurement rows of all sub-environments'
episodes [bytes]."""
INPUT_CHUNK = 256
"""Action periods of exogenous input rows (current noise, waves) drawn at a time."""
_AUTORESET = (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP)


class TrackingVectorEnv(gym.vector.VectorEnv):
    """``num_envs`` copies of :class:`~auvtrack.envs.TrackingEnv`, stepped in one compiled call.

    Sub-environment i behaves as ``TrackingEnv(**kwargs, sample_offset=i,
    sample_stride=num_envs)`` reset with seed ``s + i`` after ``reset(seed=s)``, and gives
    the same observations, rewards, terminations and truncations bit for bit for the
    same actions (``tests/test_envs_vector.py``): the reward is the same function
    (:mod:`auvtrack.envs._kernel`), the plant the same RK4 step of the same plant kernel
    after the saturation of eq. (2), the observation the same compiled function of the
    same measured state (with a ``measurement`` model: the same schedule, drawn from the
    same episode seed, :attr:`episode_seeds`). Only stepping is compiled; a reset (rare:
    once an episode) draws its start and its measurement schedule in Python from the
    sub-environment's own ``np_random``.

    Parameters
    ----------
    num_envs : int
        Number of sub-environments N, at least 1.
    autoreset_mode : AutoresetMode or str
        ``"NextStep"`` (default, Gymnasium's): the step after a sub-environment's episode
        ended resets it, ignores its action and returns its first observation with reward
        0 and neither flag. ``"SameStep"``: it is reset in the step that ended it, whose
        observation is the new episode's first; the last one is in
        ``info["final_obs"]`` and its info in ``info["final_info"]`` (each with its
        ``_``-mask), as :class:`gymnasium.vector.SyncVectorEnv` does.
    threads : bool
        Step the sub-environments on numba's threads (``prange``) instead of a serial
        compiled loop; default False. Measured on 2 shared cores (docs/rl.md), the threads
        lost badly whenever the cores were oversubscribed (numba's OpenMP workers spin at
        every step's barrier: 2,700 env steps/s at N = 64 against 102,000 serial, load
        average 5.6); on idle cores they split the vehicles between them.
    **kwargs
        The options of :class:`TrackingEnv` (control period, time step, duration, reward,
        sensor noise, ``measurement``, ``loop_profile``, current, environment, ``domain``,
        ...), for every sub-environment;
        not ``render_mode``, nor the sample offset and stride (the vector environment
        sets them).

    Notes
    -----
    ``info`` holds, per key of :class:`TrackingEnv`'s info (:data:`INFO_FIELDS`), an array
    over the sub-environments and its ``_key`` mask (all True): a sub-environment being
    reset reports its new start. ``domain`` draws sub-environment i's e-th episode from
    sample ``i + N e`` (:mod:`auvtrack.envs._domain`); a seeded reset starts e at 0.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        *,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        threads: bool = False,
        **kwargs,
    ):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise ConfigError(f"num_envs: expected an integer >= 1, got {num_envs!r}")
        if num_envs < 1:
            raise ConfigError(f"num_envs: expected an integer >= 1, got {num_envs}")
        for key in ("render_mode", "sample_offset", "sample_stride"):
            if kwargs.get(key) not in (None, False):
                raise ConfigError(
                    f"{key}: not an option of TrackingVectorEnv (see its docstring); "
                    f"use TrackingEnv for it"
                )
            kwargs.pop(key, None)
        try:
            mode = AutoresetMode(autoreset_mode)
        except ValueError:
            raise ConfigError(
                f"autoreset_mode: expected one of {[m.value for m in _AUTORESET]}, "
                f"got {autoreset_mode!r}"
            ) from None
        if mode not in _AUTORESET:
            raise ConfigError(
                f"autoreset_mode: expected one of {[m.value for m in _AUTORESET]}, "
                f"got {mode.value!r}"
            )
        if not isinstance(threads, bool):
            raise ConfigError(f"threads: expected true or false, got {threads!r}")
        # one single environment checks the options and holds what every sub-environment
        # shares: the reference on the grid, the limits, the reward weights, the nominal plant
        self._base = base = TrackingEnv(**kwargs)
        n = int(num_envs)
        self.num_envs = n
        self.autoreset_mode = mode
        self.metadata = {
            **self.metadata,
            "autoreset_mode": mode,
            "render_fps": base.metadata["render_fps"],
        }
        self.single_observation_space = base.observation_space
        self.single_action_space = base.action_space
        self.observation_space = batch_space(base.observation_space, n)
        self.action_space = batch_space(base.action_space, n)
        self.control_period = base.control_period
        self.n_steps = base.n_steps
        self.tau_max = base.tau_max

        plant = base.plant  # the base environment is never reset: the nominal plant
        nominal = plant_model(
            plant.vehicle, plant.current, time_step=plant.time_step, environment=plant.environment
        )
        self._model = nominal
        self._kernel = nominal.kernel
        self._substeps = base._substeps
        self._h = base.plant.time_step
        self._step_fn = compiled_step(self._kernel, parallel=threads)
        self._applied_idx = np.array(nominal.applied_index(), dtype=np.int64)
        self._weights = np.array(
            [base.position_weight, base.heading_weight, base.velocity_weight, base.control_weight]
        )
        self._penalty = -1.0 if base.termination_penalty is None else base.termination_penalty
        self._bounded = base.reward == "bounded"

        n_p, n_x = nominal.params.shape[0], nominal.n_state
        stream = nominal.inputs(0)
        self._varying = not getattr(stream, "constant", False)
        n_w = np.asarray(stream.take(1)).shape[-1]
        rows = INPUT_CHUNK * self._substeps if self._varying else 1
        self._pp = np.zeros((n, n_p))
        self._x = np.zeros((n, n_x))
        self._w = np.zeros((n, rows, n_w))
        self._w0 = np.zeros(n, dtype=np.int64)  # plant step of each sub-env's first row
        self._streams: list = [None] * n
        self._tau = np.zeros((n, 3))
        self._kp = np.zeros(n, dtype=np.int64)
        self._k = np.zeros(n, dtype=np.int64)
        self._episode = np.zeros(n, dtype=np.int64)
        self._rngs: list[np.random.Generator | None] = [None] * n
        self._seeds = np.zeros(n, dtype=np.int64)
        # the sensor noise of every control instant of an episode, drawn at its reset
        self._sensor_noise = base.plant.sensor_noise
        self._noisy = self._sensor_noise is not None
        noise_rows = self.n_steps + 1 if self._noisy else 1
        # the measurement schedule of every control instant (source steps and their noise)
        self._measurement = base.measurement
        measured = self._measurement is not None
        meas_rows = self.n_steps + 1 if measured else 1
        need = n * (noise_rows * 48 + (meas_rows * 64 if measured else 0))
        if need > MAX_NOISE_BYTES:
            raise ConfigError(
                f"sensor_noise, measurement: {n} episodes of {self.n_steps} steps need "
                f"{need / 1e9:.1f} GB of noise and measurement rows; shorten the duration"
            )
        self._noise = np.zeros((n, noise_rows, 6))
        self._measured = measured
        self._meas_src = np.zeros((n, meas_rows, 2), dtype=np.int64)
        self._meas_noise = np.zeros((n, meas_rows, 6))
        # the recent plant states of each sub-environment (ring_len[i] rows of its own,
        # grown when an episode's schedule needs more), as the compiled loop's ring
        self._ring = np.zeros((n, 1, 6))
        self._ring_len = np.ones(n, dtype=np.int64)
        self._sensed = self._sensed_args()
        self._ref = base._ref
        self._obs = np.zeros((n, 12), dtype=np.float32)
        # per sub-environment: the measured eta, nu and their 12 features (float64)
        self._scratch = np.zeros((n, 18))
        self._info = np.zeros((n, INFO_FIELDS.end))
        self._rewards = np.zeros(n)
        self._terminations = np.zeros(n, dtype=np.bool_)
        self._truncations = np.zeros(n, dtype=np.bool_)
        # sub-environments whose episode ended in the last step (NextStep resets them in
        # the next), and how many
        self._pending = np.zeros(n, dtype=np.bool_)
        self._ended = 0
        self._actions = np.zeros((n, 3))
        self._all = np.ones(n, dtype=np.bool_)
        self._started = False

    # --- sub-environments -------------------------------------------------------
    def _reset_one(self, i: int, given) -> None:
        """Sub-environment i to the start of its next episode, as TrackingEnv.reset."""
        base = self._base
        rng = self._rngs[i]
        if rng is None:
            rng, _ = seeding.np_random()
            self._rngs[i] = rng
        if base.domain is None:
            # the base environment is never reset: its plant is the nominal one
            model, eta_start, nu_start = (
                self._model,
                base.plant.initial_position,
                base.plant.initial_velocity,
            )
        else:
            draw = draw_of(base.domain, i, self.num_envs, int(self._episode[i]))
            self._episode[i] += 1
            parts = base.episode_parts(draw)
            model = self._model_for(parts)
            eta_start, nu_start = parts.initial_position, parts.initial_velocity
        eta0, nu0, seed = base.episode_start(rng, given, eta_start, nu_start)
        self._seeds[i] = seed
        bundle, stream = plant_bundle(model, eta0, nu0, 0, seed)
        self._pp[i] = bundle.pp
        self._x[i] = bundle.xp
        self._tau[i] = 0.0
        self._kp[i] = 0
        self._k[i] = 0
        self._streams[i] = stream
        self._w0[i] = 0
        self._fill_inputs(i)
        if self._sensor_noise is not None:
            # Plant.reset's noise source: a generator of the episode's seed, read at every
            # control instant t = k * substeps * h in time order, as TrackingEnv measures
            self._noise[i] = sensor_rows(
                self._sensor_noise, seed, self._noise.shape[1], self._substeps, self._h
            )
        if self._measured:
            sched = episode_schedule(self._measurement, self.n_steps, self._substeps, self._h, seed)
            self._meas_src[i] = sched.src
            self._meas_noise[i] = sched.noise
            if sched.ring_len > self._ring.shape[1]:
                ring_bytes = self.num_envs * sched.ring_len * 6 * 8
                if ring_bytes > MAX_NOISE_BYTES:
                    # an outage or a run of dropouts as long as the episode: every
                    # sub-env's ring would hold that many plant states
                    raise ConfigError(
                        f"measurement: episode {int(self._episode[i])} of sub-env {i} shows "
                        f"a state {sched.ring_len - 1} plant steps old, so {self.num_envs} "
                        f"rings of recent states need {ring_bytes / 1e9:.1f} GB; shorten "
                        f"the outages or the dropout runs, or use fewer envs"
                    )
                # the others keep their rows: each reads slot step % its own ring_len
                ring = np.zeros((self.num_envs, sched.ring_len, 6))
                ring[:, : self._ring.shape[1]] = self._ring
                self._ring = ring
                self._sensed = self._sensed_args()
            self._ring_len[i] = sched.ring_len
            self._ring[i, 0] = self._x[i, 0:6]  # step 0, the ring's slot 0 % ring_len

    def _model_for(self, parts: EpisodeDraw):
        """The plant model of a drawn episode; ConfigError unless it shares the kernel."""
        model = plant_model(
            parts.vehicle, parts.current, time_step=self._h, environment=parts.environment
        )
        if model.kernel != self._kernel or model.params.shape != self._model.params.shape:
            raise ConfigError(
                "domain: a drawn plant must have the environment's plant kernel (the same "
                "current, waves and actuator effects, their values may differ); give the "
                "environment the current or environment the domain draws"
            )
        if model.applied_index() != self._model.applied_index():
            raise ConfigError("domain: a drawn plant must lag the same actuator channels")
        return model

    def _fill_inputs(self, i: int) -> None:
        """The next :data:`INPUT_CHUNK` periods of sub-environment i's input rows."""
        w = np.asarray(self._streams[i].take(self._w.shape[1]))
        if self._varying:
            self._w0[i] = self._kp[i]
            self._w[i] = w
        else:
            self._w[i, 0] = w[0]

    def _reset_envs(self, mask: np.ndarray, given) -> None:
        for i in np.flatnonzero(mask):
            self._reset_one(int(i), given)
        observe_all(
            mask,
            self._x,
            self._noise,
            self._noisy,
            self._sensed,
            self._tau,
            self._applied_idx,
            self._ref,
            self._k,
            self._kp,
            self._h,
            self._scratch,
            self._obs,
            self._info,
        )

    def _sensed_args(self) -> tuple:
        """The measurement arguments of the compiled step (:func:`._kernel._observe`), made
        again when the ring grows."""
        return (self._measured, self._meas_src, self._meas_noise, self._ring, self._ring_len)

    def _info_dict(self, rows: np.ndarray) -> dict:
        """The info of the rows (n, INFO_FIELDS.end): a key per field, with its mask.

        One copy of the rows and one block of masks, handed out as views of their own
        (nothing the environment writes again): building it costs a few microseconds.
        """
        rows = rows.copy()
        masks = np.ones((len(_INFO_SLICES), rows.shape[0]), dtype=np.bool_)
        out = {}
        for j, (name, sl) in enumerate(_INFO_SLICES):
            out[name] = rows[:, sl]
            out["_" + name] = masks[j]
        return out

    # --- Gymnasium API -----------------------------------------------------------
    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        """Reset every sub-environment (or those of ``options["reset_mask"]``).

        ``seed``: None (each keeps or makes its ``np_random``), an int s (sub-environment
        i gets s + i) or a list of N ints or None. Other ``options`` as TrackingEnv's.
        """
        n = self.num_envs
        if seed is None:
            seeds: list = [None] * n
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            seeds = [int(seed) + i for i in range(n)]
        else:
            if not isinstance(seed, (list, tuple)):
                raise ConfigError(f"seed: expected None, an integer or {n} seeds, got {seed!r}")
            seeds = list(seed)
            if len(seeds) != n:
                raise ConfigError(f"seed: expected {n} seeds, one per sub-environment")
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is None:
            mask = self._all
        elif not (isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == (n,)):
            raise ConfigError(f"options.reset_mask: expected a bool array of shape ({n},)")
        given = start_options(options)
        for i in np.flatnonzero(mask):
            if seeds[i] is not None:
                self._rngs[i], _ = seeding.np_random(seeds[i])
                self._episode[i] = 0
        self._reset_envs(mask, given)
        self._terminations[mask] = False
        self._truncations[mask] = False
        self._pending[mask] = False
        self._ended = int(self._pending.sum())
        self._started = True
        return self._obs.copy(), self._info_dict(self._info)

    def step(self, actions):
        if not self._started:
            raise RuntimeError("step() before reset(): call reset() first")
        a = actions if type(actions) is np.ndarray else np.asarray(actions)
        if a.shape != (self.num_envs, 3) or a.dtype.kind not in "iuf":
            raise ConfigError(
                f"actions: expected real numbers of shape ({self.num_envs}, 3), "
                f"got {a.dtype} {a.shape}"
            )
        big = load_actions(a, self._actions)
        if not big <= ACTION_LIMIT:  # NaN fails too
            raise ConfigError(
                f"actions: entries must be finite and within +-{ACTION_LIMIT:g} (the action "
                f"space is [-1, 1]; larger entries saturate), got {big}"
            )
        if self._ended:  # NextStep: reset now, these sub-environments' actions are ignored
            for i in np.flatnonzero(self._pending):
                self._reset_one(int(i), (None, None))
        if self._varying:
            for i in np.flatnonzero(self._kp - self._w0 >= self._w.shape[1]):
                self._fill_inputs(int(i))
        self._ended = self._step_fn(
            self._pending,
            self._actions,
            self.tau_max,
            self._pp,
            self._w,
            self._w0,
            self._varying,
            self._noise,
            self._noisy,
            self._sensed,
            self._x,
            self._tau,
            self._kp,
            self._k,
            self._ref,
            self._h,
            self._substeps,
            self.n_steps,
            self._applied_idx,
            self._weights,
            self._bounded,
            self._penalty,
            self._base.max_position_error,
            self._scratch,
            self._obs,
            self._rewards,
            self._terminations,
            self._truncations,
            self._info,
        )
        info = self._info_dict(self._info)
        if self._ended and self.autoreset_mode == AutoresetMode.SAME_STEP:
            done = self._pending.copy()
            final_obs = np.full(self.num_envs, None, dtype=object)
            for i in np.flatnonzero(done):
                final_obs[i] = self._obs[i].copy()
            for key in list(info):
                if key.startswith("_"):
                    info[key] = done.copy()
            self._reset_envs(done, (None, None))
            final_info = info
            info = self._info_dict(self._info)
            info["final_obs"], info["_final_obs"] = final_obs, done
            info["final_info"], info["_final_info"] = final_info, done.copy()
            self._pending[:] = False
            self._ended = 0
        return (
            self._obs.copy(),
            self._rewards.copy(),
            self._terminations.copy(),
            self._truncations.copy(),
            info,
        )

    @property
    def episode_seeds(self) -> np.ndarray:
        """(N,) the seed of each sub-environment's current episode (its measurement, Remark
        6 noise and plant inputs), as :attr:`TrackingEnv.episode_seed`."""
        return self._seeds.copy()

    def render(self):
        return None

    def __repr__(self) -> str:
        return f"TrackingVectorEnv(num_envs={self.num_envs})"

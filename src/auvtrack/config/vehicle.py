"""``[vehicle]``: a preset plant with any coefficient overridden, or every one given, and
building it.

Every key is optional and defaults to the preset's value (``preset = "paper"`` unless
given), so ``[vehicle] preset = "cybership2"`` is CyberShip II as published and a key
such as ``inertia_z`` or ``damping.linear`` changes only that coefficient.

``preset = "none"`` is a vehicle given by its coefficients: ``rigid_body_mass``,
``inertia_z`` and ``tau_max`` are required and every coefficient not written is zero
(no damping, no disturbance d, no added mass), never the paper AUV's. A ``[vehicle]``
that gives ``rigid_body_mass`` and no ``preset`` is such a vehicle too: its own mass says
it is not the paper AUV modified (write ``preset = "paper"`` for that). A model-based
controller's ``nominal`` model of it defaults to ``"plant"``, the vehicle itself.

The resolved config lists every coefficient, each with where it came from (the preset's
name, "given" or "zero": :func:`coefficient_sources`). Keys (SI units, SNAME symbols;
see :class:`auvtrack.vehicles.Vehicle`)::

    preset           one of auvtrack.vehicles.PRESETS, or "none"
    name             label in reports ("" = the preset's, "modified" when changed)
    rigid_body_mass  m [kg]
    x_g              centre of gravity ahead of the origin [m]
    inertia_z        I_z about the origin [kg m^2]
    added_mass       M_A, 3 x 3 [kg, kg m, kg m^2]
    mass             the diagonal of M = M_RB + M_A [kg, kg, kg m^2]; given alone it sets
                     the added mass's diagonal to mass - diag(M_RB)
    tau_max          actuator limits of eq. (2) [N, N, N m], 0 = no actuator
    [vehicle.damping]      D(nu) = linear + |u| abs_u + |v| abs_v + |r| abs_r
                           + u^2 u2 + v^2 v2 + r^2 r2, each 3 x 3 [SI]
    [vehicle.disturbance]  d(nu) = constant + u u_ + ... + sin(r) sin_r, each (3,) [N, N, N m]
    [vehicle.crossflow]    enabled, length [m], draft [m], drag_coefficient, density
                           [kg/m^3], strips: strip-theory cross-flow drag

Physical checks (M symmetric positive definite, non-negative linear damping and
added-mass diagonals, ...) are those of :class:`~auvtrack.vehicles.Vehicle`, run at
parse time, and name the key.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import Field, ValidationInfo, model_validator

from .._validation import ConfigError
from ..controllers.options import Option, Options
from ..vehicles import DAMPING_TERMS, DISTURBANCE_TERMS, PRESETS, CrossflowDrag, Vehicle, preset
from .declared import Declared, declared
from .fields import PosFloat, Vec3, Vec3NonNeg, Vec3Pos, _length, _Section
from .limits import MAX_COUNT

Mat3 = Annotated[list[Vec3], _length(3)]

_FROM_PRESET: Any = None
"""Default of a key that is not given: ``VehicleConfig._fill_from_preset`` (a "before"
validator) puts the preset's value there, so a parsed config never holds it."""

NO_PRESET = "none"
"""``[vehicle] preset`` of a vehicle given by its coefficients (unwritten ones zero)."""

if TYPE_CHECKING:
    PresetName = str
else:  # the names of auvtrack.vehicles.PRESETS and "none", checked by pydantic
    PresetName = Literal[PRESETS + (NO_PRESET,)]

VEHICLE_PRESETS = PRESETS

_REQUIRED = {
    "rigid_body_mass": "its rigid-body mass m [kg]",
    "inertia_z": "its yaw moment of inertia I_z [kg m^2]",
    "tau_max": "its actuator limits [N, N, N m]",
}
"""The keys a vehicle with no preset cannot do without (zero would be no vehicle)."""


def preset_of(data: dict) -> str:
    """``[vehicle] preset`` of a raw table: as given; ``"none"`` when it is not given but
    ``rigid_body_mass`` is (a vehicle of its own); else ``"paper"``."""
    if "preset" in data:
        return data["preset"]
    return NO_PRESET if "rigid_body_mass" in data else "paper"


def preset_for(name: str, cache: dict | None = None) -> Vehicle | None:
    """The preset ``name``, built once per ``cache`` (one dict per :func:`parse_config`, so a
    parse builds each preset it reads once and a later build gets a fresh one); None for
    ``"none"``."""
    if name == NO_PRESET:
        return None
    if cache is None:
        return preset(name)
    if name not in cache:
        cache[name] = preset(name)
    return cache[name]


def _presets_of(info: ValidationInfo) -> dict | None:
    """The parse's preset cache, passed as pydantic validation context (None outside a parse)."""
    return info.context.get("presets") if isinstance(info.context, dict) else None


class DampingConfig(_Section):
    """``[vehicle.damping]``: D(nu) as the sum of 3 x 3 matrices times the damping basis."""

    linear: Mat3 = Field(
        _FROM_PRESET, description="D_L, the constant part [kg/s, kg m/s, kg m^2/s]"
    )
    abs_u: Mat3 = Field(_FROM_PRESET, description="coefficient matrix of |u|")
    abs_v: Mat3 = Field(_FROM_PRESET, description="coefficient matrix of |v|")
    abs_r: Mat3 = Field(_FROM_PRESET, description="coefficient matrix of |r|")
    u2: Mat3 = Field(_FROM_PRESET, description="coefficient matrix of u^2")
    v2: Mat3 = Field(_FROM_PRESET, description="coefficient matrix of v^2")
    r2: Mat3 = Field(_FROM_PRESET, description="coefficient matrix of r^2")


class DisturbanceConfig(_Section):
    """``[vehicle.disturbance]``: d(nu) as the sum of (3,) vectors times the disturbance basis."""

    constant: Vec3 = Field(_FROM_PRESET, description="constant part [N, N, N m]")
    u: Vec3 = Field(_FROM_PRESET, description="coefficient of u")
    v: Vec3 = Field(_FROM_PRESET, description="coefficient of v")
    r: Vec3 = Field(_FROM_PRESET, description="coefficient of r")
    u2: Vec3 = Field(_FROM_PRESET, description="coefficient of u^2")
    v2: Vec3 = Field(_FROM_PRESET, description="coefficient of v^2")
    r2: Vec3 = Field(_FROM_PRESET, description="coefficient of r^2")
    u3: Vec3 = Field(_FROM_PRESET, description="coefficient of u^3")
    v3: Vec3 = Field(_FROM_PRESET, description="coefficient of v^3")
    r3: Vec3 = Field(_FROM_PRESET, description="coefficient of r^3")
    sin_u: Vec3 = Field(_FROM_PRESET, description="coefficient of sin(u)")
    sin_v: Vec3 = Field(_FROM_PRESET, description="coefficient of sin(v)")
    sin_r: Vec3 = Field(_FROM_PRESET, description="coefficient of sin(r)")


def _hull(name: str, doc: str, unit: str = "m") -> Option:
    # checked positive when the drag is enabled (build_vehicle); 0 while it is off
    return Option(name, 0.0, unit=unit, doc=doc, ge=0, bounded=False)


CROSSFLOW = Options(
    Option("enabled", False, doc="apply the cross-flow drag"),
    _hull("length", "hull length L [m]"),
    _hull("draft", "draft T [m]"),
    _hull("drag_coefficient", "2-D cross-flow drag coefficient C_d", unit=""),
    Option("density", 1026.0, unit="kg/m^3", doc="water density [kg/m^3]", gt=0, bounded=False),
    Option("strips", 20, doc="number of strips", ge=1, le=MAX_COUNT),
)
"""The keys of ``[vehicle.crossflow]``, declared once (schema, resolved TOML, docs)."""


@declared(CROSSFLOW)
class CrossflowConfig(Declared):
    """``[vehicle.crossflow]``: strip-theory cross-flow drag in sway and yaw."""


_SCALARS = ("rigid_body_mass", "x_g", "inertia_z")


class VehicleConfig(_Section):
    """``[vehicle]``: a preset plant with any coefficient overridden (module docstring)."""

    preset: PresetName = Field(
        "paper",
        description="base vehicle: 'paper' (Section 4 AUV), 'cybership2', 'otter', or "
        "'none' (unwritten coefficients zero)",
    )
    name: str = Field("", description="label in reports; empty = the preset's")
    rigid_body_mass: PosFloat = Field(_FROM_PRESET, description="rigid-body mass m [kg]")
    x_g: float = Field(_FROM_PRESET, description="centre of gravity ahead of the origin x_g [m]")
    inertia_z: PosFloat = Field(_FROM_PRESET, description="yaw moment of inertia I_z [kg m^2]")
    added_mass: Mat3 = Field(_FROM_PRESET, description="added mass M_A [kg, kg m, kg m^2]")
    mass: Vec3Pos = Field(_FROM_PRESET, description="diagonal of M = M_RB + M_A [kg, kg, kg m^2]")
    tau_max: Vec3NonNeg = Field(_FROM_PRESET, description="actuator limits [N, N, N m] (eq. 2)")
    damping: DampingConfig = Field(default_factory=DampingConfig)
    disturbance: DisturbanceConfig = Field(default_factory=DisturbanceConfig)
    crossflow: CrossflowConfig = Field(default_factory=CrossflowConfig)

    @model_validator(mode="before")
    @classmethod
    def _fill_from_preset(cls, data, info: ValidationInfo):
        if data is None:
            data = {}
        if not isinstance(data, dict):
            return data  # pydantic reports the wrong type, naming the field
        name = preset_of(data)
        if not isinstance(name, str) or name not in PRESETS + (NO_PRESET,):
            return data  # pydantic reports the wrong preset, naming the field
        for sub in ("damping", "disturbance", "crossflow"):
            if sub in data and not isinstance(data[sub], dict):
                return data
        if name == NO_PRESET:
            return _fill_with_zeros(data)
        veh = preset_for(name, _presets_of(info))
        assert veh is not None  # a preset's name
        given = dict(data)
        out = dict(data)
        for key in _SCALARS:
            out.setdefault(key, float(getattr(veh, key)))
        out.setdefault("tau_max", veh.tau_max.tolist())
        damping = dict(given.get("damping", {}))
        for b, key in enumerate(DAMPING_TERMS):
            damping.setdefault(key, veh.damping[:, :, b].tolist())
        out["damping"] = damping
        dist = dict(given.get("disturbance", {}))
        basis = np.asarray(veh.disturbance)  # a built Vehicle has it (never None)
        for b, key in enumerate(DISTURBANCE_TERMS):
            dist.setdefault(key, basis[:, b].tolist())
        out["disturbance"] = dist
        if "crossflow" not in given and veh.crossflow is not None:
            cf = veh.crossflow
            out["crossflow"] = {
                "enabled": True,
                "length": cf.length,
                "draft": cf.draft,
                "drag_coefficient": cf.drag_coefficient,
                "density": cf.density,
                "strips": cf.strips,
            }
        rb = None
        if _numbers(out["rigid_body_mass"]) and _numbers(out["inertia_z"]):
            rb = [float(out["rigid_body_mass"])] * 2 + [float(out["inertia_z"])]
        if "added_mass" not in given:
            added = veh.added_mass.copy()
            if "mass" in given and _numbers(given["mass"], 3) and rb is not None:
                for i in range(3):
                    # a mass below the rigid body's is reported against mass (check_vehicle)
                    if float(given["mass"][i]) >= rb[i]:
                        added[i, i] = float(given["mass"][i]) - rb[i]
            out["added_mass"] = added.tolist()
        if "mass" not in given and rb is not None and _matrix3(out["added_mass"]):
            out["mass"] = [rb[i] + float(out["added_mass"][i][i]) for i in range(3)]
        return out


def check_required(data, also_given: tuple = ()) -> None:
    """ConfigError naming the first key a ``preset = "none"`` table ``data`` lacks (the
    keys in ``also_given`` come from elsewhere, e.g. ``[actuators] tau_max``)."""
    if not isinstance(data, dict) or preset_of(data) != NO_PRESET or not _plausible(data):
        return
    for key, what in _REQUIRED.items():
        if key not in data and key not in also_given:
            raise ConfigError(
                f"vehicle.{key}: required for a vehicle with no preset (preset = "
                f'"none", or rigid_body_mass given without a preset): {what}; '
                f'write preset = "paper" to modify the paper AUV instead'
            )


def _plausible(data: dict) -> bool:
    """Whether the required keys that are given are positive numbers: a wrong one is
    reported by pydantic, naming it, before a missing one is."""
    for key in _REQUIRED:
        if key not in data:
            continue
        value = data[key]
        if key == "tau_max":
            ok = _numbers(value, 3) and all(v >= 0 for v in value)
        else:
            ok = _numbers(value) and value > 0
        if not ok:
            return False
    return True


def _fill_with_zeros(data: dict) -> dict:
    """A ``preset = "none"`` table: the required keys checked, every other coefficient zero."""
    if not _plausible(data):
        return data  # pydantic names the wrong key
    check_required(data)
    out = {**data, "preset": NO_PRESET}
    out.setdefault("x_g", 0.0)
    zero3 = [[0.0] * 3 for _ in range(3)]
    out["damping"] = {k: zero3 for k in DAMPING_TERMS} | dict(data.get("damping", {}))
    out["disturbance"] = {k: [0.0] * 3 for k in DISTURBANCE_TERMS} | dict(
        data.get("disturbance", {})
    )
    rb = None
    if _numbers(out["rigid_body_mass"]) and _numbers(out["inertia_z"]):
        rb = [float(out["rigid_body_mass"])] * 2 + [float(out["inertia_z"])]
    if "added_mass" not in data:
        added = [[0.0] * 3 for _ in range(3)]
        if "mass" in data and _numbers(data["mass"], 3) and rb is not None:
            for i in range(3):
                # a mass below the rigid body's is reported against mass (check_vehicle)
                if float(data["mass"][i]) >= rb[i]:
                    added[i][i] = float(data["mass"][i]) - rb[i]
        out["added_mass"] = added
    if "mass" not in data and rb is not None and _matrix3(out["added_mass"]):
        out["mass"] = [rb[i] + float(out["added_mass"][i][i]) for i in range(3)]
    return out


def coefficient_sources(vc: VehicleConfig) -> dict:
    """Where each coefficient of a resolved ``[vehicle]`` came from, keyed like the table
    (``{"inertia_z": "paper", "damping": {"linear": "given", ...}, ...}``).

    A value equal to the preset's is the preset's (named); with ``preset = "none"`` an
    all-zero value is ``"zero"``; any other value was given. Computed from the values,
    so a resolved config read back says the same.
    """
    base = preset_for(vc.preset)
    ref = {} if base is None else VehicleConfig.model_validate({"preset": vc.preset}).model_dump()
    label = vc.preset if base is not None else "zero"

    def source(value, reference) -> str:
        if base is None:
            return "zero" if not np.any(np.asarray(value, dtype=float)) else "given"
        return label if value == reference else "given"

    keys = (*_SCALARS, "added_mass", "mass", "tau_max")
    out: dict = {k: source(getattr(vc, k), ref.get(k)) for k in keys}
    if out["mass"] != label or base is None:
        out["mass"] = "M_RB + M_A"  # checked to agree (check_vehicle), given or not
    for sub in ("damping", "disturbance"):
        values = getattr(vc, sub).model_dump()
        out[sub] = {k: source(v, ref.get(sub, {}).get(k)) for k, v in values.items()}
    return out


def source_comments(vc: VehicleConfig) -> dict:
    """The resolved TOML's comment of each ``[vehicle]`` key: its description and where its
    value came from (:func:`coefficient_sources`), nested like the table."""

    def comments(model, sources: dict) -> dict:
        fields = type(model).model_fields
        out: dict = {}
        for key, src in sources.items():
            if isinstance(src, dict):
                out[key] = comments(getattr(model, key), src)
            else:
                out[key] = f"{fields[key].description}; source: {src}"
        return out

    return comments(vc, coefficient_sources(vc))


def check_vehicle(vc: VehicleConfig, base: Vehicle | None = None) -> Vehicle:
    """Build the vehicle of a filled-in ``[vehicle]`` once and return it (as
    :func:`build_vehicle`): ConfigError naming the key when the coefficients are unphysical
    or ``mass`` disagrees with the rigid body and added mass. ``base`` is the preset
    ``vc.preset`` when the caller has it already (built anew when not given)."""
    rb = (vc.rigid_body_mass, vc.rigid_body_mass, vc.inertia_z)
    for i in range(3):
        derived = abs(vc.mass[i] - (rb[i] + vc.added_mass[i][i])) <= 1e-12 * abs(vc.mass[i])
        if vc.mass[i] < rb[i] and not derived:
            raise ConfigError(
                f"vehicle.mass[{i}]: must be at least the rigid-body part "
                f"{rb[i]} (the added mass takes the rest), got {vc.mass[i]}"
            )
    veh = build_vehicle(vc, base)
    diag = veh.mass
    want = np.asarray(vc.mass, dtype=float)
    bad = np.abs(want - diag) > 1e-12 * np.abs(diag)
    if np.any(bad):
        i = int(np.argmax(bad))
        rb = diag[i] - veh.added_mass[i, i]
        raise ConfigError(
            f"vehicle.mass[{i}]: disagrees with M = M_RB + M_A = {diag[i]} "
            f"(rigid body {rb} + added_mass[{i}][{i}]); give mass or "
            f"added_mass, got {want[i]}"
        )
    return veh


def _matrix3(value) -> bool:
    return isinstance(value, list) and len(value) == 3 and all(_numbers(r, 3) for r in value)


def _numbers(value, n: int | None = None) -> bool:
    if n is None:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    return isinstance(value, list) and len(value) == n and all(_numbers(v) for v in value)


def build_vehicle(vc: VehicleConfig, base: Vehicle | None = None) -> Vehicle:
    """The plant of ``[vehicle]``: the preset, with every coefficient the config overrides.

    ``base`` is the preset ``vc.preset`` when the caller has built it already; otherwise it
    is built here, once. When the config changes nothing, the preset itself is returned.
    A ``preset = "none"`` vehicle has no base: its ``preset`` is "" (built from scratch, so a
    controller's nominal model defaults to it). ConfigError naming the key when the
    coefficients are unphysical.
    """
    if base is None and vc.preset != NO_PRESET:
        base = preset(vc.preset)
    damping = np.stack(
        [np.asarray(getattr(vc.damping, k), dtype=float) for k in DAMPING_TERMS], axis=-1
    )
    dist = np.stack(
        [np.asarray(getattr(vc.disturbance, k), dtype=float) for k in DISTURBANCE_TERMS], axis=-1
    )
    cf = vc.crossflow
    if cf.enabled:
        for key in ("length", "draft", "drag_coefficient"):
            if getattr(cf, key) <= 0:
                raise ConfigError(
                    f"vehicle.crossflow.{key}: must be positive when the "
                    f"cross-flow drag is enabled, got {getattr(cf, key)}"
                )
    crossflow = (
        CrossflowDrag(
            length=cf.length,
            draft=cf.draft,
            drag_coefficient=cf.drag_coefficient,
            density=cf.density,
            strips=cf.strips,
        )
        if cf.enabled
        else None
    )
    veh = Vehicle(
        rigid_body_mass=vc.rigid_body_mass,
        x_g=vc.x_g,
        inertia_z=vc.inertia_z,
        added_mass=np.asarray(vc.added_mass, dtype=float),
        damping=damping,
        disturbance=dist,
        crossflow=crossflow,
        tau_max=np.asarray(vc.tau_max, dtype=float),
        name=base.name if base is not None else (vc.name or "custom vehicle"),
        preset=vc.preset if base is not None else "",
    )
    if base is None:
        return veh
    same = np.array_equal(veh.params, base.params) and np.array_equal(veh.tau_max, base.tau_max)
    name = vc.name or (base.name if same else f"{base.name}, modified")
    if same and name == base.name:
        return base  # the preset as published: its own object
    return veh if name == veh.name else veh.replace(name=name)

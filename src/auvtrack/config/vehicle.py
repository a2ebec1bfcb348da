"""``[vehicle]``: a preset plant with any coefficient overridden, or every one given, and
building it.

Every key is optional and defaults to the preset's value (``preset = "paper"`` unless
given), so ``[vehicle] preset = "cybership2"`` is CyberShip II as published and a key
such as ``inertia_z`` or ``damping.linear`` changes only that coefficient. The
resolved config lists every coefficient. Keys (SI units, SNAME symbols; see
:class:`auvtrack.vehicles.Vehicle`)::

    preset           one of auvtrack.vehicles.PRESETS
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
from .declared import Declared, section_model
from .fields import PosFloat, Vec3, Vec3NonNeg, Vec3Pos, _length, _Section
from .limits import MAX_COUNT

Mat3 = Annotated[list[Vec3], _length(3)]

_FROM_PRESET: Any = None
"""Default of a key that is not given: ``VehicleConfig._fill_from_preset`` (a "before"
validator) puts the preset's value there, so a parsed config never holds it."""

if TYPE_CHECKING:
    PresetName = str
else:  # the names of auvtrack.vehicles.PRESETS, checked by pydantic (a run-time Literal)
    PresetName = Literal[PRESETS]

VEHICLE_PRESETS = PRESETS


def preset_for(name: str, cache: dict | None = None) -> Vehicle:
    """The preset ``name``, built once per ``cache`` (one dict per :func:`parse_config`, so a
    parse builds each preset it reads once and a later build gets a fresh one)."""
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

if TYPE_CHECKING:

    class CrossflowConfig(Declared):
        """``[vehicle.crossflow]``: strip-theory cross-flow drag in sway and yaw."""

else:
    CrossflowConfig = section_model(
        "CrossflowConfig",
        CROSSFLOW,
        "``[vehicle.crossflow]``: strip-theory cross-flow drag in sway and yaw.",
        __name__,
    )


_SCALARS = ("rigid_body_mass", "x_g", "inertia_z")


class VehicleConfig(_Section):
    """``[vehicle]``: a preset plant with any coefficient overridden (module docstring)."""

    preset: PresetName = Field(
        "paper", description="base vehicle: 'paper' (Section 4 AUV), 'cybership2', 'otter'"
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
        if not isinstance(data, dict) or data.get("preset", "paper") not in PRESETS:
            return data  # pydantic reports the wrong type or preset, naming the field
        for sub in ("damping", "disturbance", "crossflow"):
            if sub in data and not isinstance(data[sub], dict):
                return data
        veh = preset_for(data.get("preset", "paper"), _presets_of(info))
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
    ConfigError naming the key when the coefficients are unphysical.
    """
    if base is None:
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
        name=base.name,
        preset=vc.preset,
    )
    same = np.array_equal(veh.params, base.params) and np.array_equal(veh.tau_max, base.tau_max)
    name = vc.name or (base.name if same else f"{base.name}, modified")
    if same and name == base.name:
        return base  # the preset as published: its own object
    return veh if name == veh.name else veh.replace(name=name)

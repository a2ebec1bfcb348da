"""auvtrack.config: a config is resolved once and each object is built once from it."""

from __future__ import annotations

import tomllib
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import auvtrack.vehicles.presets as presets
from auvtrack.config import build, build_scenario, load_config, parse_config, resolved_toml
from auvtrack.controllers import controller_class
from auvtrack.controllers.identifier import NominalModel

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
RUN_CONFIGS = sorted(
    p.name for p in EXAMPLES.glob("*.toml") if "campaign" not in tomllib.loads(p.read_text())
)


@pytest.fixture
def counted(monkeypatch):
    """Counts of preset constructions (by name), controller constructions and plant bindings."""
    counts: Counter = Counter()
    for name, make in list(presets._PRESETS.items()):

        def counting(make=make, name=name):
            counts[f"preset {name}"] += 1
            return make()

        monkeypatch.setitem(presets._PRESETS, name, counting)
    bind = NominalModel.bind_plant

    def counting_bind(self, vehicle):
        counts["bind_plant"] += 1
        bind(self, vehicle)

    monkeypatch.setattr(NominalModel, "bind_plant", counting_bind)

    def count_controller(kind):
        cls = controller_class(kind)
        init = cls.__init__

        def counting_init(self, **options):
            counts[f"controller {kind}"] += 1
            init(self, **options)

        monkeypatch.setattr(cls, "__init__", counting_init)

    counts.count_controller = count_controller  # type: ignore[attr-defined]
    return counts


def test_run_configs_found():
    assert {"paper.toml", "cybership2_current.toml", "waves.toml"} <= set(RUN_CONFIGS)
    assert "campaign.toml" not in RUN_CONFIGS


@pytest.mark.parametrize("name", RUN_CONFIGS)
def test_every_example_round_trips(name):
    c = load_config(EXAMPLES / name)
    assert parse_config(tomllib.loads(resolved_toml(c))) == c


def test_parse_builds_the_preset_once(counted):
    counted.count_controller("proposed")
    parse_config({})
    # the preset fills the defaults and is the plant the check builds: one construction
    assert counted == Counter({"preset paper": 1, "controller proposed": 1})


@pytest.mark.parametrize(
    ("name", "kind", "expected"),
    [
        ("paper.toml", "proposed", {"preset paper": 1}),
        # b-orl's own model is the preset it is told (nominal defaults to vehicle.preset):
        # one construction for the plant, one for the controller's calm-water model
        ("cybership2_current.toml", "b-orl", {"preset cybership2": 2}),
    ],
)
def test_build_makes_each_object_once(counted, name, kind, expected):
    cfg = load_config(EXAMPLES / name)
    counted.count_controller(kind)
    counted.clear()
    scenario = build(cfg)
    assert counted == Counter({**expected, f"controller {kind}": 1})
    assert scenario.controller.name == kind
    assert scenario.vehicle.preset == cfg.vehicle.preset


def test_build_binds_the_plant_only_when_told_it(counted):
    cfg = parse_config({"vehicle": {"preset": "cybership2"}, "controller": {"kind": "b-orl"}})
    plant_cfg = parse_config(
        {"vehicle": {"preset": "cybership2"}, "controller": {"kind": "b-orl", "nominal": "plant"}}
    )
    counted.count_controller("b-orl")
    counted.clear()
    build(cfg)
    assert counted["bind_plant"] == 0
    counted.clear()
    scenario = build(plant_cfg)
    # one controller, bound once to the one vehicle; the Scenario keeps it (no bound copy)
    assert counted == Counter({"preset cybership2": 1, "controller b-orl": 1, "bind_plant": 1})
    assert scenario.controller.plant_vehicle is scenario.vehicle
    np.testing.assert_array_equal(
        scenario.controller.nominal_inertia, np.diag(scenario.vehicle.mass_matrix())
    )


def test_build_scenario_is_build():
    assert build_scenario is build
    a, b = build(parse_config({})), build_scenario({})
    assert a.describe() == b.describe()

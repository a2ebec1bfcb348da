"""The Option capabilities the config sections needed: a number that may be one of some
names, a list of points with a fewest count, and a key with no default (REQUIRED). Each is
checked by Option.check (a controller's constructor), the controller's pydantic model and a
declared section's model, and each bad value is named with its reason."""

from __future__ import annotations

import inspect
import pickle

import numpy as np
import pytest
from pydantic import ValidationError

from auvtrack import ConfigError
from auvtrack.config.declared import section_model
from auvtrack.config.limits import _at_least
from auvtrack.options import REQUIRED, Option, Options

HOLD = Option(
    "hold",
    "step",
    unit="s",
    names=("step", "controller"),
    gt=0,
    validators=(_at_least(1e-9, "s"),),
    bounded=False,
    doc="a period or a name",
)
POINTS = Option(
    "waypoints",
    [[0.0, 0.0], [1.0, 2.0]],
    kind="points",
    size=2,
    min_count=2,
    ge=-100,
    le=100,
    unit="m",
    doc="[x, y] pairs",
)
PATH = Option("path", REQUIRED, kind="str", doc="a file")


# --- a number or one of the names -------------------------------------------------------
def test_a_named_number_takes_a_name_or_a_number():
    assert HOLD.kind == "float"  # inferred from the names, the default being one
    assert HOLD.check("controller") == "controller"
    assert HOLD.check(2) == 2.0 and isinstance(HOLD.check(2), float)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("sample", "expected a number [s] or one of ['step', 'controller'], got 'sample'"),
        (True, "expected a number [s] or one of ['step', 'controller'], got True"),
        ([1.0], "expected a number [s] or one of ['step', 'controller'], got [1.0]"),
        (0, "must be positive, got 0.0"),
        (float("nan"), "must be finite, got nan"),
    ],
)
def test_a_named_number_names_the_reason(value, message):
    with pytest.raises(ValueError) as exc:
        HOLD.check(value)
    assert str(exc.value) == message
    with pytest.raises(ConfigError) as exc2:
        Options(HOLD).resolve({"hold": value})
    assert str(exc2.value) == f"hold: {message}"


def test_a_named_number_is_declared_for_numbers_only():
    with pytest.raises(ValueError, match="names are for a number option"):
        Option("frame", "body", kind="str", names=("body",))
    with pytest.raises(ValueError, match="names are for a number option"):
        Option("k", "auto", names=("auto",), ge=0, le=10, search=(1, 2))
    with pytest.raises(ValueError, match="must be at least 1"):
        Option("k", 0, kind="int", names=("auto",), ge=1, bounded=False)  # its default checked
    assert Option("n", "auto", kind="int", names=("auto",), ge=1, le=9).check(3) == 3


def test_a_name_is_never_packed():
    assert HOLD.code(0.5) == 0.5
    with pytest.raises(ValueError, match="'step' is not packed"):
        HOLD.code("step")


def test_a_named_number_in_the_tables():
    assert HOLD.type_text() == 'float \\| "step" \\| "controller"'
    assert HOLD.default_text() == '"step"'
    assert 'hold : float or {"step", "controller"}' in Options(HOLD).numpydoc()


def test_a_named_number_in_a_section_model():
    model = section_model("HoldProbe", Options(HOLD), "a probe", __name__)
    assert model().hold == "step"
    assert model(hold="controller").hold == "controller"
    assert model(hold=1).hold == 1.0
    assert model(hold=0.5).model_dump() == {"hold": 0.5}  # a name or a number, no warning
    for bad, reason in [
        ("sample", "expected a number [s] or one of ['step', 'controller'], got 'sample'"),
        (0, "greater than 0"),  # pydantic's own bound: the config reads it "must be positive"
        (1e-12, "must be at least 1e-09 s"),  # the declared validator, on the number
    ]:
        with pytest.raises(ValidationError) as exc:
            model(hold=bad)
        (err,) = exc.value.errors()
        assert err["loc"] == ("hold",) and reason in err["msg"]
    schema = model.model_json_schema()["properties"]["hold"]
    assert {"type": "number"} in schema["anyOf"]


def test_a_named_number_in_a_controller_model():
    model = Options(HOLD).model("probe")
    assert model(kind="probe").hold == "step"
    assert model(kind="probe", hold=0.25).hold == 0.25
    with pytest.raises(ValidationError, match="expected a number"):
        model(kind="probe", hold="sample")


# --- a list of points ---------------------------------------------------------------------
def test_points_are_checked_point_by_point():
    out = POINTS.check([[0, 0], (3, 4), np.array([5.0, 6.0])])
    assert out.shape == (3, 2) and out.dtype == np.float64
    assert out.tolist() == [[0.0, 0.0], [3.0, 4.0], [5.0, 6.0]]


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ([[0, 0]], "expected at least 2 points, got 1"),
        ([], "expected at least 2 points, got 0"),
        ([[0, 0], [1, 1, 1]], "point 1: expected 2 values, got 3"),
        ([[0, 0], 1.0], "point 1: expected 2 values, got 1.0"),  # never broadcast
        ([[0, 0], [1, "a"]], "point 1: expected numbers, got [1, 'a']"),
        ([[0, 0], [1, 200]], "point 1: values must be at most 100, got [1.0, 200.0]"),
        ("0,0;1,1", "expected a list of points, got '0,0;1,1'"),
        (3.0, "expected a list of points, got 3.0"),
    ],
)
def test_bad_points_are_named(value, message):
    with pytest.raises(ValueError) as exc:
        POINTS.check(value)
    assert str(exc.value) == message


def test_points_are_declared_with_their_count():
    with pytest.raises(ValueError, match="min_count is for a list of points"):
        Option("gain", [1.0, 1.0, 1.0], min_count=2, ge=0, le=1)
    with pytest.raises(ValueError, match="one lower"):
        Option("p", [[0.0, 0.0]], kind="points", size=2)  # coordinates bounded, or say so
    with pytest.raises(ValueError, match="expected at least 3 points, got 2"):
        Option("p", [[0, 0], [1, 1]], kind="points", size=2, min_count=3, bounded=False)
    with pytest.raises(ValueError, match="is not packed"):
        POINTS.code(POINTS.default)
    assert POINTS.type_text() == "list of float[2] (at least 2)"
    assert POINTS.default_text() == "[[0, 0], [1, 2]]"
    assert POINTS.bounds_text() == "[-100, 100]"


def test_points_in_a_section_model():
    model = section_model("PointsProbe", Options(POINTS), "a probe", __name__)
    assert model().waypoints == [[0.0, 0.0], [1.0, 2.0]]
    assert model(waypoints=[[1, 2], [3, 4], [5, 6]]).waypoints[2] == [5.0, 6.0]
    for bad, loc, reason in [
        ([[0, 0]], ("waypoints",), "expected at least 2 points, got 1"),
        ([[0, 0], [1, 2, 3]], ("waypoints", 1), "expected 2 values, got 3"),
        ([[0, 0], [1, 101]], ("waypoints", 1, 1), "less than or equal to 100"),
    ]:
        with pytest.raises(ValidationError) as exc:
            model(waypoints=bad)
        (err,) = exc.value.errors()
        assert err["loc"] == loc and reason in err["msg"]


def test_points_in_a_controller_model():
    model = Options(POINTS).model("probe")
    assert model(kind="probe", waypoints=[[1, 1], [2, 2]]).waypoints == [[1.0, 1.0], [2.0, 2.0]]
    with pytest.raises(ValidationError, match="expected at least 2 points"):
        model(kind="probe", waypoints=[[1, 1]])


# --- a key with no default ----------------------------------------------------------------
def test_a_required_option_must_be_given():
    opts = Options(PATH, Option("speed", 1.0, gt=0, le=10))
    assert PATH.required and not opts["speed"].required
    assert opts.resolve({"path": "t.csv"}) == {"path": "t.csv", "speed": 1.0}
    with pytest.raises(ConfigError) as exc:
        opts.resolve({"speed": 2.0})
    assert str(exc.value) == "path: required"
    with pytest.raises(ConfigError, match="path: expected a non-empty string"):
        opts.resolve({"path": ""})
    assert opts.defaults() == {"speed": 1.0}  # a required option has none
    assert opts.signature().parameters["path"].default is inspect.Parameter.empty
    with pytest.raises(TypeError):
        opts.signature().bind(None)  # the constructor cannot be called without it


def test_a_required_option_is_declared_with_its_kind():
    with pytest.raises(ValueError, match="a required option needs its kind"):
        Option("path", REQUIRED)
    assert PATH.default_text() == "required"
    assert "A file. Required." in Options(PATH).numpydoc()
    assert pickle.loads(pickle.dumps(PATH)).required  # REQUIRED pickles as the one constant
    assert repr(REQUIRED) == "REQUIRED"


def test_a_required_option_in_the_models():
    model = section_model("PathProbe", Options(PATH), "a probe", __name__)
    assert model(path="t.csv").path == "t.csv"
    with pytest.raises(ValidationError) as exc:
        model()
    assert exc.value.errors()[0]["type"] == "missing"
    ctrl = Options(PATH).model("probe")
    with pytest.raises(ValidationError) as exc:
        ctrl(kind="probe")
    assert exc.value.errors()[0]["type"] == "missing"

"""auvtrack.controllers.options: one declaration per option, and what is derived from it."""

from __future__ import annotations

import inspect
import math
import subprocess
import sys

import numpy as np
import pytest

from auvtrack import ConfigError
from auvtrack.config import controller_model, controller_schema, parse_config
from auvtrack.controllers import BUILTIN, CONTROLLERS, ProposedController, builtin_controllers
from auvtrack.controllers.options import (
    BEGIN_MARK,
    END_MARK,
    Entry,
    Layout,
    Option,
    Options,
    options_reference,
    update_reference,
)

# --- Option.check --------------------------------------------------------------------


def test_vector_option_broadcasts_a_number_and_copies():
    opt = Option("g", 1.5, kind="vector", gt=0.0, le=10.0)
    np.testing.assert_array_equal(opt.check(2), [2.0, 2.0, 2.0])
    given = np.array([1.0, 2.0, 3.0])
    out = opt.check(given)
    given[0] = 9.0
    np.testing.assert_array_equal(out, [1.0, 2.0, 3.0])
    assert out.dtype == np.float64


@pytest.mark.parametrize(
    "value, message",
    [
        ([1.0, 2.0], "expected 3 values, got 2"),
        ([1.0, "a", 3.0], "expected numbers"),
        (["1", "2", "3"], "expected numbers"),
        ([1.0, math.nan, 3.0], "values must be finite"),
        ([1.0, 0.0, 3.0], "values must be positive"),
        ([1.0, 11.0, 3.0], "values must be at most 10"),
        (True, "expected numbers"),
        ([[1.0, 2.0, 3.0]], "expected numbers"),
    ],
)
def test_vector_option_refuses(value, message):
    opt = Option("g", 1.5, kind="vector", gt=0.0, le=10.0)
    with pytest.raises(ValueError, match=message):
        opt.check(value)


@pytest.mark.parametrize(
    "opt, value, message",
    [
        (Option("k", 1.0, gt=0.0, le=5.0), 0.0, "must be positive, got 0.0"),
        (Option("k", 1.0, gt=0.0, le=5.0), 6, "must be at most 5, got 6.0"),
        (Option("k", 1.0, ge=0.5, lt=5.0), 5.0, "must be less than 5"),
        (Option("k", 1.0, ge=0.5, lt=5.0), 0.4, "must be at least 0.5"),
        (Option("k", 1.0, ge=0.0, le=5.0), -1.0, "must be non-negative"),
        (Option("k", 1.0, gt=0.5, le=5.0), 0.5, "must be greater than 0.5"),
        (Option("k", 1.0, gt=0.0, le=5.0), "1", "expected a number, got '1'"),
        (Option("k", 1.0, gt=0.0, le=5.0), True, "expected a number"),
        (Option("k", 1.0, gt=0.0, le=5.0), math.inf, "must be finite"),
        (Option("n", 3, ge=1, le=10), 2.0, "expected an integer"),
        (Option("n", 3, ge=1, le=10), 11, "must be at most 10"),
        (Option("n", 3, ge=1, le=10), True, "expected an integer"),
        (Option("f", True), 1, "expected true or false"),
        (Option("c", "a", choices={"a": 0.0, "b": 1.0}), "z", r"expected one of \['a', 'b'\]"),
    ],
)
def test_scalar_options_refuse_with_the_reason(opt, value, message):
    with pytest.raises(ValueError, match=message):
        opt.check(value)


def test_numpy_scalars_are_accepted_and_normalised():
    assert Option("n", 3, ge=1, le=10).check(np.int64(4)) == 4
    assert type(Option("n", 3, ge=1, le=10).check(np.int64(4))) is int
    assert type(Option("k", 1.0, gt=0.0, le=5.0).check(np.float32(2.5))) is float
    assert Option("f", True).check(np.bool_(False)) is False


def test_declarations_are_checked_when_made():
    with pytest.raises(ValueError, match="one lower"):
        Option("k", 1.0)  # a number needs finite bounds
    with pytest.raises(ValueError, match="search"):
        Option("k", 1.0, gt=0.0, le=5.0, search=(0.1, 50.0))
    with pytest.raises(ValueError, match="must be at most 5"):
        Option("k", 9.0, gt=0.0, le=5.0)  # the default itself is valid
    with pytest.raises(ValueError, match="twice"):
        Options(Option("a", True), Option("a", False))


def test_choice_codes_and_flags_pack_as_numbers():
    c = Option("c", "b", choices={"a": 0.0, "b": 2.0})
    assert c.code("b") == 2.0
    assert Option("f", True).code(True) == 1.0 and Option("f", True).code(False) == 0.0
    with pytest.raises(ValueError, match="no codes"):
        Option("c", "a", choices=("a", "b")).code("a")


# --- Layout ----------------------------------------------------------------------------


class _Obj:
    pass


def test_layout_offsets_follow_the_declaration_and_pack_in_order():
    opts = Options(
        Option("g", 1.0, kind="vector", gt=0, le=9),
        Option("k", 2.0, gt=0, le=9),
        Option("mode", "b", choices={"a": 0.0, "b": 1.0}),
        Option("n", 2, ge=1, le=9),
    )
    lay = Layout(
        opts,
        "k",
        "g",
        "mode",
        "n",
        Entry("twice", 3, lambda c: 2 * c.g),
        Entry("centres", "n", lambda c: np.arange(c.n, dtype=float)),
    )
    assert [lay.offset(x) for x in ("k", "g", "mode", "n", "twice", "centres")] == [
        0,
        1,
        4,
        5,
        6,
        9,
    ]
    assert lay.fixed_size == 9
    obj = _Obj()
    obj.g, obj.k, obj.mode, obj.n = np.array([1.0, 2.0, 3.0]), 2.0, "b", 2
    np.testing.assert_array_equal(lay.pack(obj), [2, 1, 2, 3, 1, 2, 2, 4, 6, 0, 1])


def test_layout_refuses_fixed_entries_after_variable_ones_and_wrong_sizes():
    opts = Options(Option("n", 2, ge=1, le=9))
    with pytest.raises(ValueError, match="after a variable"):
        Layout(opts, Entry("c", "n", lambda c: []), "n")
    lay = Layout(opts, "n", Entry("c", 2, lambda c: [1.0]))
    obj = _Obj()
    obj.n = 2
    with pytest.raises(ValueError, match="expected 2"):
        lay.pack(obj)
    with pytest.raises(KeyError):
        Layout(opts, "n", Entry("c", "n", lambda c: []), Entry("d", "n", lambda c: [])).offset("d")


@pytest.mark.parametrize("kind", sorted(BUILTIN))
def test_every_layout_entry_sits_at_its_offset(kind):
    """Each packed option's value is found at the offset its declaration gives."""
    cls = CONTROLLERS[kind]
    ctrl = cls()
    p = ctrl.params_vector()
    for item in cls.params.entries:
        if isinstance(item, Option) and item.name in cls.params._offsets:
            off = cls.params.offset(item.name)
            code = np.atleast_1d(item.code(getattr(ctrl, item.name)))
            np.testing.assert_array_equal(p[off : off + code.size], code, err_msg=item.name)


# --- every built-in controller's declaration -----------------------------------------


@pytest.mark.parametrize("kind", sorted(BUILTIN))
def test_every_option_is_documented_and_bounded(kind):
    for opt in CONTROLLERS[kind].options:
        assert opt.doc, f"{kind}.{opt.name}: no description"
        if opt.kind in ("float", "int", "vector"):
            assert math.isfinite(opt.low) and math.isfinite(opt.high), opt.name
            if opt.plant is None:
                assert opt.search is not None, f"{kind}.{opt.name}: no search bounds"
        if (
            opt.search is not None
            and opt.kind == "float"
            and not opt.nullable
            and opt.default > 0
            and opt.search[0] > 0
        ):
            assert opt.search[0] <= opt.default <= opt.search[1], opt.name


@pytest.mark.parametrize("kind", sorted(BUILTIN))
def test_signature_and_settings_come_from_the_declaration(kind):
    cls = CONTROLLERS[kind]
    sig = inspect.signature(cls.__init__)
    params = [p for p in sig.parameters.values() if p.name != "self"]
    assert [p.name for p in params] == cls.options.names()
    assert all(p.kind is p.KEYWORD_ONLY for p in params)
    assert list(cls().settings()) == cls.options.names()
    assert "Parameters\n----------" in cls.__doc__


def test_constructor_keywords_work_as_before():
    c = ProposedController(sample_time=0.01, feedback_gain=8.0)
    assert c.sample_time == 0.01 and c.feedback_gain == 8.0
    np.testing.assert_array_equal(c.filter_gain, [1.2, 1.2, 1.2])
    assert c.basis.size == 12


def test_unknown_keyword_has_a_hint():
    with pytest.raises(
        ConfigError,
        match="feedbak_gain: unknown option for controller "
        "'proposed'; did you mean 'feedback_gain'",
    ):
        ProposedController(feedbak_gain=8.0)


@pytest.mark.parametrize(
    "kw, message",
    [
        ({"n_neurons": 10001}, "n_neurons: must be at most 10000"),
        ({"rbf_width": 1e-300}, "rbf_width: must be at least 0.001"),
        ({"aux_threshold": 1e-320}, "aux_threshold: must be at least 1e-6"),
        ({"sample_time": 9223372036854775807}, "sample_time: must be at most 1e6"),
        ({"rbf_low": 2.0, "rbf_high": 1.0}, "rbf_high: must exceed rbf_low"),
    ],
)
def test_magnitudes_are_bounded(kw, message):
    """Issue 10: nothing reaching arithmetic or an allocation is unbounded."""
    with pytest.raises(ConfigError, match=message):
        ProposedController(**kw)


# --- the [controller] schema -----------------------------------------------------------


def test_config_and_constructor_give_the_same_message():
    with pytest.raises(ConfigError) as a:
        ProposedController(aux_gain=[30.0, -1.0, 30.0])
    with pytest.raises(ConfigError) as b:
        parse_config({"controller": {"aux_gain": [30.0, -1.0, 30.0]}})
    assert str(b.value) == f"controller.{a.value}"


@pytest.mark.parametrize(
    "raw, message",
    [
        (
            {"kind": "pid", "n_neurons": 3},
            "controller.n_neurons: unknown option for controller 'pid'",
        ),
        (
            {"kind": "b-orl", "identifier_neurons": 20000},
            "controller.identifier_neurons: must be at most 10000",
        ),
        (
            {"kind": "l-orl", "identifier_rbf_high": -4.0},
            "controller.identifier_rbf_high: must exceed identifier_rbf_low (-3.0)",
        ),
        ({"kind": "pid", "anti_windup": "clamp"}, "controller.anti_windup: expected one of"),
        ({"kind": "pid", "tracking_time": 0.0}, "controller.tracking_time: must be positive"),
        ({"sample_time": 1e7}, "controller.sample_time: must be at most 1e6"),
    ],
)
def test_config_errors_name_the_option(raw, message):
    with pytest.raises(ConfigError) as info:
        parse_config({"controller": raw})
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_plant_defaults_fill_the_options_that_describe_the_plant():
    c = parse_config(
        {
            "simulation": {"time_step": 0.002, "duration": 1.0},
            "vehicle": {"mass": [30.0, 28.0, 3.0], "tau_max": [60, 60, 4]},
            "controller": {"kind": "pid"},
        }
    )
    o = c.controller.options
    assert o["sample_time"] == 0.002 and o["tau_max"] == [60.0, 60.0, 4.0]
    # the controller's model is the preset the plant started from, not the modified plant
    assert o["nominal"] == "paper" and o["nominal_inertia"] == [25.8, 24.6612, 2.76]


def test_model_is_the_declaration():
    model = controller_model("proposed")
    fields = model.model_fields
    assert set(fields) == {"kind", *ProposedController.options.names()}
    assert fields["feedback_gain"].default == 6.0
    assert fields["filter_gain"].default == [1.2, 1.2, 1.2]
    extra = fields["feedback_gain"].json_schema_extra
    assert extra == {"symbol": "K_s", "equation": "eq. (22)", "unit": "1/s", "search": [0.6, 60.0]}


def test_schema_is_a_union_discriminated_by_kind():
    schema = controller_schema()
    assert schema["discriminator"]["propertyName"] == "kind"
    kinds = set(schema["discriminator"]["mapping"])
    assert {"proposed", "l-orl", "b-orl", "pid", "backstepping"} <= kinds
    props = schema["$defs"]["ProposedControllerConfig"]["properties"]
    assert props["n_neurons"]["maximum"] == 10000
    assert props["feedback_gain"]["exclusiveMinimum"] == 0.0


def test_search_space_is_the_tuners_box():
    space = ProposedController.options.search_space()
    assert space["feedback_gain"] == (0.6, 60.0)
    assert "tau_max" not in space and "sample_time" not in space


def test_markdown_table_lists_every_option():
    table = ProposedController.options.markdown_table()
    lines = table.splitlines()
    assert len(lines) == 2 + len(ProposedController.options)
    row = next(line for line in lines if line.startswith("| `feedback_gain`"))
    assert "| 6 | 1/s | K_s | eq. (22) | (0, 10000] | [0.6, 60] |" in row


def test_update_reference_rewrites_between_the_marks_from_the_builtins(tmp_path):
    doc = tmp_path / "controllers.md"
    doc.write_text(f"# head\n\n{BEGIN_MARK}\nstale\n{END_MARK}\ntail\n", encoding="utf-8")
    assert update_reference(doc) is True  # no controllers given: the built-in ones
    text = doc.read_text(encoding="utf-8")
    assert "stale" not in text and text.startswith("# head\n\n") and text.endswith("tail\n")
    generated = text.partition(BEGIN_MARK)[2].partition(END_MARK)[0].strip()
    assert generated == options_reference(builtin_controllers()).strip()
    assert update_reference(doc) is False  # up to date: the file is left alone


def test_pydantic_is_imported_by_the_first_model_not_by_import_auvtrack():
    code = (
        "import sys, auvtrack\n"
        "from auvtrack.controllers import ProposedController\n"
        "print('pydantic' in sys.modules)\n"
        "ProposedController.options.model('proposed')\n"
        "print('pydantic' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "True"]

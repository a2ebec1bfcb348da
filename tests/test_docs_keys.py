"""The README and docs/*.md name only config keys, presets and controllers that exist.

Three kinds of mention are read from the markdown:

- TOML blocks (```` ```toml ````): every key of every table, in the context of the block's
  own ``[reference] kind`` and ``[controller] kind``; the block's ``kind``, ``preset``,
  ``nominal`` and ``[campaign] controllers`` values;
- inline code and command lines: ``[section]``, ``[section] key`` and dotted keys such as
  ``controller.feedback_gain`` or ``--set sensor_noise.enabled=true``;
- presets and controller kinds in code: ``preset("cybership2")``, ``controller="pid"``,
  ``--controller pid``, ``controller.kind = "policy"``, and the ``PRESETS`` tuple a
  comment spells out.

A key exists when the config loader (``auvtrack.config.parse_config``, and for
``[campaign]`` / ``[uncertainty]`` the campaign parser) does not call it unknown: each key
is set alone to a value of no valid type, and the loader must object to the value, not to
the key. So keys the loader accepts in another place (``[actuators] tau_max``) count as
the loader counts them, and nothing here mirrors the schema by hand.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

import auvtrack.actuators
import auvtrack.campaign
import auvtrack.metrics
from auvtrack import ConfigError
from auvtrack.campaign import parse_campaign, parse_uncertainty
from auvtrack.campaign.tune import parse_tune
from auvtrack.config import REFERENCE_KINDS, parse_config
from auvtrack.controllers import CONTROLLERS, PYTHON_CONTROLLERS
from auvtrack.vehicles import PRESETS

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

# the tables of a campaign file; every other table is a run config's
CAMPAIGN_TABLES = ("campaign", "uncertainty", "tune")
# a TOML block with one of these tables is a pyproject.toml, not a config
PYPROJECT_TABLES = ("project", "build-system", "tool")
# a dotted name ending so is a file (campaign.toml, metrics.json), not a key
FILE_ENDINGS = "toml csv md json jsonl parquet png npz mat html py db zip lock yml txt".split()
# config sections that are also modules of the package: `metrics.iae` is a function
MODULE_OF_SECTION = {
    "metrics": auvtrack.metrics,
    "campaign": auvtrack.campaign,
    "actuators": auvtrack.actuators,
}


class _NoValue:
    """A value no config field accepts, so the loader objects to the value or the key."""

    def __repr__(self) -> str:
        return "<no value>"


NO_VALUE = _NoValue()


def _known_kinds() -> set[str]:
    return set(CONTROLLERS) | set(PYTHON_CONTROLLERS)


def _unknown(call) -> str | None:
    """The loader's message when it calls something unknown, else None."""
    try:
        call()
    except ConfigError as exc:
        message = str(exc)
        if re.search(r"\bunknown\b", message):
            return message
    return None


def _nest(path: tuple[str, ...], value) -> dict:
    out = value
    for part in reversed(path):
        out = {part: out}
    return out


def key_problem(path: tuple[str, ...], context: dict[str, str] | None = None) -> str | None:
    """Why the config key ``path`` (section, ..., key) does not exist, or None if it does.

    ``context`` gives the ``reference`` and ``controller`` kinds the key is read with;
    without one, a reference or controller key exists when any kind has it.
    """
    context = context or {}
    section = path[0]
    if section in CAMPAIGN_TABLES:
        if len(path) == 1:
            return None
        if section == "campaign":
            return _unknown(lambda: parse_campaign({"campaign": {path[1]: NO_VALUE}}))
        if section == "tune":
            return _unknown(lambda: parse_tune({"tune": {path[1]: NO_VALUE}}))
        return _unknown(lambda: parse_uncertainty({path[1]: NO_VALUE}))
    if section in ("reference", "controller") and len(path) == 2 and path[1] != "kind":
        if section in context:
            kinds = [context[section]]
        else:
            kinds = sorted(REFERENCE_KINDS) if section == "reference" else sorted(CONTROLLERS)
        messages = []
        for kind in kinds:
            message = _unknown(
                lambda kind=kind: parse_config({section: {"kind": kind, path[1]: NO_VALUE}})
            )
            if message is None:
                return None
            messages.append(message)
        return messages[0]
    if len(path) == 1:
        return _unknown(lambda: parse_config({section: {}}))
    return _unknown(lambda: parse_config(_nest(path, NO_VALUE)))


def _leaves(table: dict, prefix: tuple[str, ...] = ()):
    for key, value in table.items():
        if isinstance(value, dict) and prefix[:1] != ("uncertainty",):
            yield from _leaves(value, (*prefix, key))
        else:
            yield (*prefix, key), value


def _toml_blocks(text: str) -> list[str]:
    return re.findall(r"^```toml\n(.*?)^```", text, flags=re.S | re.M)


def _without_fences(text: str) -> str:
    return re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)


def _code_spans(text: str) -> list[str]:
    return re.findall(r"`([^`\n]+)`", _without_fences(text))


def _command_lines(text: str) -> list[str]:
    blocks = re.findall(r"^```(?:sh|console|bash)\n(.*?)^```", text, flags=re.S | re.M)
    return [line for block in blocks for line in block.splitlines()]


def toml_problems(block: str) -> list[str]:
    """Unknown keys, kinds and presets of one TOML block."""
    data = tomllib.loads(block)
    if any(table in data for table in PYPROJECT_TABLES):
        return []
    problems = []
    context = {
        section: data[section]["kind"]
        for section in ("reference", "controller")
        if isinstance(data.get(section), dict) and "kind" in data[section]
    }
    kind = context.get("controller")
    if kind is not None and kind not in _known_kinds():
        problems.append(f"controller.kind = {kind!r}: no such controller")
        context.pop("controller")
    ref = context.get("reference")
    if ref is not None and ref not in REFERENCE_KINDS:
        problems.append(f"reference.kind = {ref!r}: no such reference")
        context.pop("reference")
    for path, value in _leaves(data):
        if path[-1] == "kind" and path[0] in ("reference", "controller"):
            continue
        message = key_problem(path, context)
        if message is not None:
            problems.append(f"[{'.'.join(path[:-1])}] {path[-1]}: {message}")
        elif path[-1] in ("preset", "nominal") and value not in (*PRESETS, "plant"):
            problems.append(f"{'.'.join(path)} = {value!r}: no such preset")
        elif path == ("campaign", "controllers"):
            problems += [
                f"campaign.controllers: {c!r}: no such controller"
                for c in value
                if c not in _known_kinds()
            ]
    return problems


DOTTED = re.compile(
    r"(?<![\w./-])(simulation|vehicle|current|initial|reference|controller|sensor_noise|"
    r"metrics|waves|wind|disturbance|actuators|campaign|uncertainty)"
    r"((?:\.[a-z_][a-z0-9_]*)+)(?![\w(-])"
)
BRACKETED = re.compile(r"^\[([a-z_]+(?:\.[a-z_]+)*)\](?:\s+([a-z_][a-z0-9_]*))?")


def mention_problems(text: str) -> list[str]:
    """Unknown keys named in inline code and command lines."""
    problems = []
    places = [*_code_spans(text), *_command_lines(text)]
    for place in places:
        for m in DOTTED.finditer(place):
            path = (m.group(1), *m.group(2).lstrip(".").split("."))
            module = MODULE_OF_SECTION.get(path[0])
            if path[-1] in FILE_ENDINGS or (module is not None and hasattr(module, path[1])):
                continue
            if path[-1] == "kind" and len(path) == 2:
                continue
            message = key_problem(path)
            if message is not None:
                problems.append(f"{'.'.join(path)}: {message}")
    for span in _code_spans(text):
        m = BRACKETED.match(span)
        if m is None:
            continue
        path = tuple(m.group(1).split("."))
        if m.group(2) and m.group(2) != "kind":
            path = (*path, m.group(2))
        message = key_problem(path)
        if message is not None:
            problems.append(f"`{span}`: {message}")
    return problems


def name_problems(text: str) -> list[str]:
    """Presets and controller kinds named in code that do not exist."""
    problems = []
    # a controller class the page itself registers (the tutorial's) exists on that page
    local = set(re.findall(r'CONTROLLERS\["([^"]+)"\]\s*=', text))
    kinds = _known_kinds() | local
    for m in re.finditer(r'\bpreset\(\s*"([^"]*)"', text):
        if m.group(1) not in PRESETS:
            problems.append(f'preset("{m.group(1)}"): no such preset')
    for pattern in (
        r'\bcontroller\s*=\s*"([^"]*)"',
        r'\bcontroller\.kind\s*=\s*"([^"]*)"',
        r"--controller\s+([a-z][a-z0-9-]*)",
        r'\bmake_controller\(\s*"([^"]*)"',
    ):
        for m in re.finditer(pattern, text):
            if m.group(1) not in kinds:
                problems.append(f"{m.group(0)}: no such controller")
    for m in re.finditer(r"\bPRESETS\b\s*#\s*\(([^)]*)\)", text):
        listed = tuple(re.findall(r'"([^"]+)"', m.group(1)))
        if listed != tuple(PRESETS):
            problems.append(f"PRESETS listed as {listed}, but it is {tuple(PRESETS)}")
    return problems


def problems(text: str) -> list[str]:
    """Every mention in ``text`` (markdown) of a key, preset or controller that does not exist."""
    out = []
    for block in _toml_blocks(text):
        out += toml_problems(block)
    return out + mention_problems(text) + name_problems(text)


def _mentions(text: str) -> int:
    """How many key mentions the checks read: a page without any checks nothing."""
    toml_keys = sum(len(list(_leaves(tomllib.loads(b)))) for b in _toml_blocks(text))
    places = [*_code_spans(text), *_command_lines(text)]
    dotted = sum(len(DOTTED.findall(p)) for p in places)
    bracketed = sum(BRACKETED.match(s) is not None for s in _code_spans(text))
    return toml_keys + dotted + bracketed


@pytest.mark.parametrize("path", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_documented_names_exist(path):
    assert problems(path.read_text(encoding="utf-8")) == []


def test_the_checks_read_the_documents():
    """The pages that document the config name many keys, and the checks see them."""
    counts = {p.name: _mentions(p.read_text(encoding="utf-8")) for p in DOCS}
    assert counts["README.md"] >= 4
    assert counts["configuration.md"] >= 40
    assert counts["vehicles-and-environment.md"] >= 10
    assert counts["campaigns-and-tuning.md"] >= 10


# ----------------------------------------------------------------------- the checks can fail
WRONG = """
A wrong key in a table:

```toml
[simulation]
duration = 90.0
time_stepp = 0.001

[controller]
kind = "pid"
feedback_gain = 6.0      # an option of "proposed", not of "pid"

[vehicle]
preset = "cybership3"

[vehicle.damping]
lineer = [1.0, 2.0, 3.0]
```

and in prose: `[metrics] t_zero`, `[wavez]`, `--set controller.feedbak_gain=4,6`,
`sensor_noise.enable`, `auvtrack.scenarios.paper(controller="ppo")`,
`auvtrack.vehicles.preset("kilo")`, `auvtrack tune c.toml --controller pdi`,
`PRESETS  # ("paper", "otter")`.

```toml
[campaign]
controllers = ["proposed", "lorl"]
sample = 200

[uncertainty]
mass_scales = { dist = "uniform", low = 0.8, high = 1.2 }

[tune]
effort_weigth = 1e-6
```
"""


def test_wrong_names_are_found():
    found = problems(WRONG)
    expected = [
        "[simulation] time_stepp",
        "[controller] feedback_gain",
        "vehicle.preset = 'cybership3'",
        "[vehicle.damping] lineer",
        "campaign.controllers: 'lorl'",
        "[campaign] sample",
        "[uncertainty] mass_scales",
        "[tune] effort_weigth",
        "`[metrics] t_zero`",
        "`[wavez]`",
        "controller.feedbak_gain",
        "sensor_noise.enable:",
        'controller="ppo"',
        'preset("kilo")',
        "--controller pdi",
        "PRESETS listed as ('paper', 'otter')",
    ]
    for start in expected:
        assert [p for p in found if p.startswith(start)], (start, found)
    assert len(found) == len(expected), found


def test_right_names_pass():
    right = WRONG
    for wrong, good in [
        ("time_stepp", "time_step"),
        ('kind = "pid"', 'kind = "proposed"'),
        ("cybership3", "cybership2"),
        ("lineer", "linear"),
        ('"lorl"', '"l-orl"'),
        ("sample =", "samples ="),
        ("mass_scales", "mass_scale"),
        ("effort_weigth", "effort_weight"),
        ("t_zero", "t0"),
        ("wavez", "waves"),
        ("feedbak_gain", "feedback_gain"),
        ("sensor_noise.enable", "sensor_noise.enabled"),
        ('"ppo"', '"policy"'),
        ('"kilo"', '"otter"'),
        ("pdi", "pid"),
        ('("paper", "otter")', '("paper", "cybership2", "otter")'),
    ]:
        right = right.replace(wrong, good)
    assert problems(right) == []


def test_keys_the_loader_moves_count_as_keys():
    """[actuators] tau_max is moved to [vehicle] by the loader: it exists."""
    assert key_problem(("actuators", "tau_max")) is None
    assert key_problem(("actuators", "tau_maxx")) is not None
    assert key_problem(("reference", "radius"), {"reference": "circle"}) is None
    assert key_problem(("reference", "radius"), {"reference": "sine"}) is not None
    assert key_problem(("reference", "radius")) is None  # some kind has it

"""A reproduction on worker processes writes what one in this process writes: every table
(CSV and Markdown) byte for byte, every run record but its wall time, every figure."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from auvtrack.experiments import RUNS, reproduce


def _without_wall(path: Path) -> list:
    """A table_extra file without its wall-time column (the one value two runs differ in)."""
    if path.suffix == ".csv":
        rows = list(csv.reader(io.StringIO(path.read_text())))
        j = rows[0].index("wall_time_s")
        return [r[:j] + r[j + 1 :] for r in rows]
    lines = path.read_text().splitlines()
    head = next(line for line in lines if "wall [s]" in line)
    j = [c.strip() for c in head.split("|")].index("wall [s]")
    return [
        line.split("|")[:j] + line.split("|")[j + 1 :] if line.startswith("|") else line
        for line in lines
    ]


def differences(a: Path, b: Path) -> list[str]:
    """What differs between two reproduction folders, besides wall times and the report."""
    out = []
    tables = sorted(p.name for p in [*a.glob("*.csv"), *a.glob("*.md")] if p.name != "report.md")
    if tables != sorted(
        p.name for p in [*b.glob("*.csv"), *b.glob("*.md")] if p.name != "report.md"
    ):
        out.append("the tables written")
    for name in tables:
        if name.startswith("table_extra."):
            same = _without_wall(a / name) == _without_wall(b / name)
        else:
            same = (a / name).read_bytes() == (b / name).read_bytes()
        if not same:
            out.append(name)
    records = sorted(p.name for p in (a / "runs").glob("*.json"))
    if records != sorted(p.name for p in (b / "runs").glob("*.json")):
        out.append("the run records written")
    for name in records:
        x = json.loads((a / "runs" / name).read_text())
        y = json.loads((b / "runs" / name).read_text())
        if list(x) != list(y) or {**x, "wall_time_s": 0} != {**y, "wall_time_s": 0}:
            out.append(f"runs/{name}")
    figures = sorted(p.name for p in a.glob("*.png"))
    if figures != sorted(p.name for p in b.glob("*.png")):
        out.append("the figures written")
    out += [n for n in figures if (a / n).read_bytes() != (b / n).read_bytes()]
    return out


def test_worker_processes_write_what_one_process_writes(short_reproduction, tmp_path):
    serial, alone = short_reproduction  # the default: one run after another, in-process
    pooled = tmp_path / "pooled"
    result = reproduce(pooled, duration=12.0, progress=False, workers=2)
    assert len(list(pooled.glob("runs/*.json"))) == len(alone["runs"]) >= len(RUNS)
    assert len(list(pooled.glob("*.png"))) >= 13
    assert differences(pooled, serial) == []
    # the folder comparison can fail: a changed table or record shows
    (pooled / "table1.csv").write_text((pooled / "table1.csv").read_text() + "\n")
    assert differences(pooled, serial) == ["table1.csv"]
    assert [r["run"] for r in result["table1"]] == [r["run"] for r in alone["table1"]]

"""auvtrack.io.caselog: the sweep's append-only log survives torn writes and double writers."""

import csv
import json

from auvtrack.io import CaseLog, is_final

COLS = ["case", "seed", "status", "message"]


def _row(case, status="ok", message=""):
    return {"case": case, "seed": case, "status": status, "message": message}


def test_appends_are_whole_lines_and_the_csv_follows(tmp_path):
    log = CaseLog(tmp_path, COLS)
    log.append([_row(0)])
    log.append([_row(1), _row(2, "diverged")])
    lines = log.jsonl.read_text().splitlines()
    assert [json.loads(x)["case"] for x in lines] == [0, 1, 2]
    with log.csv.open() as fh:
        assert [r["status"] for r in csv.DictReader(fh)] == ["ok", "ok", "diverged"]


def test_a_torn_last_line_is_dropped_and_said(tmp_path):
    log = CaseLog(tmp_path, COLS)
    log.append([_row(0), _row(1)])
    with log.jsonl.open("ab") as fh:
        fh.write(b'{"case": 2, "seed": 2, "sta')  # power cut mid-write
    rows, repair = log.load()
    assert sorted(rows) == [0, 1]
    assert repair.torn_line and repair.messages(log.jsonl)[0].endswith("that case runs again")
    log.append([_row(2)])  # no record glued onto the stub
    assert [json.loads(x)["case"] for x in log.jsonl.read_text().splitlines()] == [0, 1, 2]


def test_duplicates_keep_one_row_per_case_preferring_a_final_one(tmp_path):
    log = CaseLog(tmp_path, COLS)
    log.append(
        [
            _row(0),
            _row(1, "error", "RuntimeError: cache file vanished"),
            _row(0),
            _row(1, "ok"),
            _row(2, "ok"),
            _row(2, "error", "OSError: gone"),
        ]
    )
    with log.jsonl.open("ab") as fh:
        fh.write(b"not json\n")
    rows, repair = log.load()
    assert repair.duplicates == 3 and repair.bad_lines == [7]
    assert {k: r["status"] for k, r in rows.items()} == {0: "ok", 1: "ok", 2: "ok"}
    assert len(log.jsonl.read_text().splitlines()) == 3  # rewritten clean
    assert log.csv.read_text().count("\n") == 4  # header + 3, rebuilt


def test_which_errors_are_final():
    assert is_final(_row(0, "ok")) and is_final(_row(0, "diverged"))
    assert is_final(_row(0, "error", "ConfigError: controller.x: bad"))
    assert not is_final(_row(0, "error", "FileNotFoundError: cache file vanished"))
    assert not is_final({"case": 0})


def test_clear_and_a_missing_log(tmp_path):
    log = CaseLog(tmp_path, COLS)
    assert log.read() == ([], log.read()[1]) and not log.read()[1].changed
    log.append([_row(0)])
    log.clear()
    assert not log.jsonl.exists() and not log.csv.exists()


def test_a_log_keyed_by_two_columns_without_a_csv_view(tmp_path):
    """A campaign's samples.jsonl: cases named by (sample, controller), no CSV while it runs."""
    log = CaseLog(tmp_path, [], name="samples.jsonl", csv=None, key=("sample", "controller"))

    def row(sample, controller, status="ok"):
        return {"sample": sample, "controller": controller, "status": status, "iae_x": 0.5}

    log.append([row(0, "pid"), row(0, "smc", "error"), row(1, "pid")])
    log.append([row(0, "smc")])  # the retried case, recorded again
    with log.jsonl.open("ab") as fh:
        fh.write(b'{"sample": 7}\n{"controller": "pid", "sample": [1]}\n{"sample": 2, "con')
    rows, repair = log.load()
    assert list(rows) == [(0, "pid"), (1, "pid"), (0, "smc")]
    assert rows[(0, "smc")]["status"] == "ok"
    assert repair.torn_line and repair.bad_lines == [5, 6] and repair.duplicates == 1
    assert repair.dropped == 4
    assert log.jsonl.name == "samples.jsonl" and not (tmp_path / "cases.csv").exists()
    assert len(log.jsonl.read_text().splitlines()) == 3  # rewritten clean
    log.clear()
    assert not log.jsonl.exists()

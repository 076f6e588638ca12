"""ferrolink.sweep rows and ferrolink.check errors."""

import importlib.util
import math
import re

import pytest

import ferrolink

PAPER = "diagrams/paper_lissajous.yaml"


def rows_of(table):
    """The rows as dicts, whether pandas made a DataFrame or not."""
    if isinstance(table, list):
        return table
    return table.to_dict("records")


def test_a_sweep_has_one_row_per_case_in_grid_order(in_repo):
    table = ferrolink.sweep(PAPER, grid={"quad.mass": [2.0, 2.6]}, seeds=2, jobs=2, stop=21)
    if importlib.util.find_spec("pandas"):
        import pandas

        assert isinstance(table, pandas.DataFrame)
        assert list(table.columns[:3]) == ["case", "seed", "quad.mass"]
    else:
        assert isinstance(table, list) and isinstance(table[0], dict)
    rows = rows_of(table)
    assert [r["case"] for r in rows] == [0, 1, 2, 3]
    assert [r["quad.mass"] for r in rows] == [2.0, 2.0, 2.6, 2.6]
    # The replicates differ in seed; every grid point gets the same seeds.
    assert rows[0]["seed"] != rows[1]["seed"]
    assert [r["seed"] for r in rows[:2]] == [r["seed"] for r in rows[2:]]
    assert all(r["status"] == "completed" and r["diverged"] is False for r in rows)
    assert all(math.isfinite(r["pos_rmse_x"]) for r in rows)
    # The row of case 2 is the metrics of that case flown alone.
    alone = ferrolink.run(PAPER, set={"quad.mass": 2.6}, stop=21, seed=rows[2]["seed"])
    assert alone.report["pos_rmse_x"] == rows[2]["pos_rmse_x"]


def test_a_sweep_takes_the_cli_specs(in_repo):
    rows = rows_of(ferrolink.sweep(PAPER, grid={"quad.mass": "2:3:3"}, stop=1))
    assert [r["quad.mass"] for r in rows] == [2.0, 2.5, 3.0]


def expected(case):
    """The `# expect: LINE:COL message` a tests/cases file declares."""
    m = re.search(r"^# expect: (\d+):(\d+) (.*)$", case.read_text(), re.M)
    return int(m.group(1)), int(m.group(2)), m.group(3)


def test_check_raises_a_located_diagram_error(repo):
    case = repo / "tests" / "cases" / "invalid-conn-unknown-port.yaml"
    line, column, message = expected(case)
    with pytest.raises(ferrolink.DiagramError) as e:
        ferrolink.check(case)
    err = e.value
    assert (err.line, err.column) == (line, column)
    assert err.file == str(case)
    assert err.message == message
    # str(e) is the rendered message, as `ferrolink check` prints it.
    assert f"{case}:{line}:{column}: error: {message}" in str(err)
    assert "did you mean `y`?" in str(err)
    assert isinstance(err, ValueError)


def test_run_raises_the_same_diagram_error(repo):
    case = repo / "tests" / "cases" / "invalid-duplicate-id.yaml"
    line, column, _ = expected(case)
    with pytest.raises(ferrolink.DiagramError) as e:
        ferrolink.run(case)
    assert (e.value.line, e.value.column) == (line, column)


def test_a_bad_override_is_a_diagram_error_and_a_good_diagram_checks(in_repo):
    with pytest.raises(ferrolink.DiagramError, match="nosuch"):
        ferrolink.check(PAPER, set={"nosuch.param": 1})
    summary = ferrolink.check(PAPER)
    assert summary["blocks"] > 10 and summary["signals"] > 0


def test_a_missing_file_is_file_not_found(tmp_path):
    for call in (ferrolink.check, ferrolink.run):
        with pytest.raises(FileNotFoundError, match="missing.yaml"):
            call(tmp_path / "missing.yaml")

import csv
import math

import pytest

from wptskin.errors import InputError
from wptskin.iotools.results import column_name, write_csv


def test_tidy_csv_round_trip(tmp_path):
    columns = {"file": None, "distance": "m", "efficiency": "", "units": None}
    rows = [{"file": "a,b.s2p", "distance": 0.01, "efficiency": 0.6123456789012345,
             "units": True},
            {"file": "c.s2p", "distance": math.nan, "efficiency": 0.5, "units": None}]
    path = write_csv(tmp_path / "out" / "t.csv", rows, columns)
    with open(path, newline="") as handle:
        back = list(csv.reader(handle))
    assert back[0] == ["file", "distance_m", "efficiency", "units"]
    assert back[1] == ["a,b.s2p", "0.01", "0.6123456789012345", "true"]
    assert back[2] == ["c.s2p", "", "0.5", ""]  # missing values are empty cells
    assert float(back[1][2]) == rows[0]["efficiency"]  # repr: no digits lost


def test_missing_column_leaves_no_file(tmp_path):
    with pytest.raises(InputError, match=r"row 0 must have the columns \['b'\]"):
        write_csv(tmp_path / "t.csv", [{"a": 1}], {"a": None, "b": None})
    assert list(tmp_path.iterdir()) == []


def test_column_name():
    assert column_name("l1", "H") == "l1_H" and column_name("k", "") == "k"


def test_text_a_spreadsheet_would_run_is_quoted(tmp_path):
    import csv

    rows = [{"name": '=HYPERLINK("http://x","y")', "value": -1.5},
            {"name": "@SUM(A1)", "value": 2.0}, {"name": "+1", "value": None},
            {"name": "plain - text", "value": 0.0}]
    path = write_csv(tmp_path / "t.csv", rows, {"name": None, "value": "m"})
    with open(path, newline="", encoding="utf-8") as handle:
        cells = list(csv.reader(handle))[1:]
    assert cells == [["'=HYPERLINK(\"http://x\",\"y\")", "-1.5"], ["'@SUM(A1)", "2.0"],
                     ["'+1", ""], ["plain - text", "0.0"]]  # numbers as they are

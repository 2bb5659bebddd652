"""Result objects: compact repr and a readable HTML table in Jupyter."""

import html
from dataclasses import dataclass

import numpy as np
import pytest

from wptskin._display import MAX_REPR, Display, format_value
from wptskin.link import coil_parameters, link_summary
from wptskin.power.budget import power_budget


@pytest.fixture(scope="module")
def results(kanada):
    budget = power_budget(kanada)
    return [link_summary(kanada), coil_parameters(kanada), budget, budget.units[0],
            budget.units[0].rectifier, budget.amplifier]


def test_reprs_are_one_short_line_with_the_key_numbers(results):
    for result in results:
        text = repr(result)
        assert "\n" not in text and len(text) <= MAX_REPR + 40
        assert text.startswith(type(result).__name__ + "(")
    summary, _, budget, *_ = results
    assert f"joint_direct={summary.joint_direct:.4g}" in repr(summary)
    assert f"efficiency={budget.efficiency:.4g}" in repr(budget)


def test_html_tables_escape_and_show_every_field(results):
    for result in results:
        page = result._repr_html_()
        assert page.startswith("<table>") and page.endswith("</table>")
        assert f"<b>{type(result).__name__}</b>" in page
        for name, value in result._display_items():
            assert f">{html.escape(name)}</th>" in page
            assert html.escape(format_value(value)) in page


def test_values_are_formatted_compactly():
    assert format_value(0.123456) == "0.1235" and format_value(3) == "3"
    assert format_value(np.array([1.0, 2.0])) == "[1, 2]"
    assert format_value(np.arange(10.0)) == "(10,) [0 .. 9]"
    assert format_value(np.full((2, 3), np.nan)) == "(2, 3) all NaN"
    assert format_value(np.ones(5, complex)) == "(5,) complex"
    assert format_value("x" * 50) == repr("x" * 37 + "...")
    assert format_value((1, 2.5)) == "(1, 2.5)" and format_value({"a": 1}) == "dict of 1"

    @dataclass(frozen=True, repr=False)
    class Evil(Display):
        name: str

    assert "&lt;script&gt;" in Evil("<script>")._repr_html_()
    many = dataclass(frozen=True, repr=False)(type("Many", (Display,), {
        "__annotations__": {f"field{i}": float for i in range(60)}}))
    long = repr(many(*range(60)))
    assert long.endswith("...)") and len(long) <= MAX_REPR + 40

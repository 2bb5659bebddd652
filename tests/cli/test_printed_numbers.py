"""Commands whose printed numbers are checked against values computed in the test: the
library's function of the same inputs, or a closed form of the coils' L, R and M (issue 19
point 8: CLI tests check numbers, not only labels). Each to its printed digits
(``printed.close``: half a unit of the last digit) or, in JSON, to 1e-12 relative (the
same computation; JSON keeps 17 digits)."""

import json
import math

import numpy as np
import pytest

from wptskin.cli import main


def check_headline(printed, rows, summary, units, pair: str) -> None:
    """The headline table's joint efficiencies and each unit's ``pair`` efficiency."""
    printed.close(rows["maximum efficiency, all RX, TX driven directly (joint_direct)"],
                  summary.joint_direct)
    printed.close(rows["maximum efficiency, all RX, through the drive loop (joint_loop)"],
                  summary.joint_loop)
    how = "TX driven directly" if pair == "pair_direct" else "through the drive loop"
    for i, unit in enumerate(units):
        printed.close(rows[f"maximum efficiency, {unit.name} alone, {how} ({pair})"],
                      getattr(summary, pair)[i])

def test_metal_prints_the_librarys_effects(capsys, root):
    """``wptskin metal``: each object's row is the library's metal_effects (1e-12: the same
    computation and JSON's 17 digits), its changes relative to the metal-free row."""
    from wptskin.iotools import read_design
    from wptskin.link.environment import metal_effects

    path = root / "coil_designs" / "kanada2025_metal.toml"
    assert main(["metal", str(path), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["objects"]
    effects = metal_effects(read_design(path))
    assert [r["name"] for r in rows] == [e.name for e in effects]
    assert [r["name"] for r in rows][:2] == ["no metal", "motors"]
    bare = effects[0]
    for row, e in zip(rows, effects, strict=True):
        assert row["l_tx_change"] == pytest.approx(e.inductance[0] / bare.inductance[0] - 1,
                                                   rel=1e-12, abs=1e-15)
        assert row["r_tx"] == pytest.approx(e.resistance[0], rel=1e-12)
        assert row["resonance_shift_tx"] == pytest.approx(e.resonance_shift[0], rel=1e-12,
                                                          abs=1e-9)
        assert [row["k_unit_1"], row["k_unit_2"], row["k_fixed_unit"]] == pytest.approx(
            list(e.coupling), rel=1e-12)
        assert row["max_efficiency_all_rx_joint_loop"] == pytest.approx(e.joint_as_driven,
                                                                        rel=1e-12)
        assert row["efficiency_at_the_loads_without_metal"] == pytest.approx(
            e.fixed_efficiency, rel=1e-12)
        assert row["efficiency_drop"] == pytest.approx(  # a difference: 1e-16 absolute
            bare.joint_as_driven - e.joint_as_driven, rel=1e-12, abs=1e-15)
    # the motors detune and absorb: less TX inductance, more resistance, a real drop
    assert rows[1]["l_tx_change"] < 0 < rows[1]["efficiency_drop"]
    assert rows[1]["r_tx"] > rows[0]["r_tx"]


def test_study_summary_and_coils_print_the_closed_forms(capsys, kanada_path, kanada,
                                                        kanada_link, printed):
    """``wptskin study``: the headline efficiencies are the link's, and each RX's k2Q1Q2
    and pair_direct are the closed forms k^2 Q_TX Q_RX and x / (1 + sqrt(1 + x))^2 of the
    coils' L, R and M, each to its printed digits."""
    from wptskin.link import link_summary

    s = link_summary(kanada, kanada_link)
    assert main(["study", str(kanada_path), "summary", "--json"]) == 0
    (headline, *_) = json.loads(capsys.readouterr().out)["tables"]
    check_headline(printed, dict(headline["rows"]), s, kanada.units, "pair_direct")
    assert main(["study", str(kanada_path), "coils", "--json"]) == 0
    link_rows = {row[0]: row[1:] for row in json.loads(capsys.readouterr().out)["tables"][1][
        "rows"]}
    p = s.parameters
    w = 2 * math.pi * kanada.frequency
    q = w * np.diag(p.inductance) / p.resistance  # Q = omega L / R of each coil
    for i in range(len(kanada.units)):
        k = p.inductance[0, i + 1] / math.sqrt(p.inductance[0, 0] * p.inductance[i + 1, i + 1])
        x = k**2 * q[0] * q[i + 1]
        printed.close(link_rows["k to TX"][i], k)
        printed.close(link_rows["k2Q1Q2"][i], x)
        printed.close(link_rows["max efficiency alone (pair_direct)"][i],
                      x / (1 + math.sqrt(1 + x)) ** 2)


def test_report_pages_print_the_links_efficiencies(tmp_path, capsys, kanada_path, kanada,
                                                   kanada_link, printed):
    """``wptskin report``: the summary page's headline table holds the link's numbers."""
    import html
    import re

    from wptskin.link import link_summary

    out = tmp_path / "report"
    assert main(["report", str(kanada_path), "-o", str(out), "--no-pdf", "--quiet",
                 "--sections", "summary"]) == 0
    capsys.readouterr()
    page = (out / "index.html").read_text(encoding="utf-8")
    cells = {html.unescape(a): html.unescape(b) for a, b in re.findall(
        r"<td>([^<]*\((?:joint|pair)_(?:direct|loop)\))</td><td>([^<]*)</td>", page)}
    check_headline(printed, cells, link_summary(kanada, kanada_link), kanada.units,
                   "pair_loop")

"""``wptskin geometry``: the drawing's numbers are the design file's coils, by closed form.

The command prints only the path it wrote (text and ``--json``); its numbers are in the
figure: the coils' drawn polylines (in cm), the panel titles and dimension labels, and the
PNG's size. The test captures the figure the command saves and checks them against values
computed here from the design file's own text (read with ``tomllib``, units by a table of
three prefixes, no wptskin code), by the closed forms of a sharp-cornered rectangular
winding of N whole turns with the default lead gap:

- ring k (k = 0 .. N-1) has sides L - 2ks by W - 2ks, s = pitch for a planar winding and 0
  for a stacked one (ring k then at z = k pitch); its start is the middle of the -x side;
- each ring is drawn up to g before its start, g = min(2 pitch, room / 2), room = half the
  innermost width; a riser of length sqrt(pitch^2 + g^2) joins it to the next;
- so the wire length is sum_k (2 (L_k + W_k) - g) + (N - 1) sqrt(pitch^2 + g^2), each ring
  has 6 vertices (start, four corners, end: 5 segments), and the path winds
  2 pi N - atan(g / (L_{N-1} / 2)) about the coil's axis.

Tolerance: the drawn points are the coil's times 100 and the closed forms a few float64
sums, so they agree to rounding (found 2.2e-16 relative on both designs); 1e-12
relative is asserted.
"""

import json
import math
import re
import struct
import tomllib
from pathlib import Path

import numpy as np
import pytest

from wptskin.cli import main

ROOT = Path(__file__).parents[2]
TX_COLOUR, RX_COLOUR = "#b5651d", "#1f5fa8"  # the figure's colours of the TX and the RX
RTOL = 1e-12  # rounding only (see the module's docstring)
_SCALE = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}


def metres(text: str) -> float:
    """``"55 cm"`` -> 0.55 [m]: the design file's lengths, read without wptskin."""
    number, unit = re.fullmatch(r"\s*([-+0-9.eE]+)\s*(m|cm|mm)\s*", text).groups()
    return float(number) * _SCALE[unit]


def winding(length, width, turns, pitch, planar):
    """The closed forms of the module's docstring: a dict of what the drawing must show."""
    step = pitch if planar else 0.0
    sides = [(length - 2 * k * step, width - 2 * k * step) for k in range(turns)]
    gap = min(2 * pitch, (width - 2 * (turns - 1) * step) / 2 / 2)
    wire = sum(2 * (lk + wk) - gap for lk, wk in sides) + (turns - 1) * math.hypot(pitch, gap)
    return {"wire_length": wire, "points": 6 * turns, "segments": 6 * turns - 1,
            "winding_angle": 2 * math.pi * turns - math.atan(gap / (sides[-1][0] / 2)),
            "outer": sides[0], "inner": sides[-1],
            "heights": [0.0] if planar else [k * pitch for k in range(turns)]}


def design_numbers(path: Path) -> dict:
    """What the design file says, in SI, and the closed forms of its TX and RX."""
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    tx, rx = data["tx"], data["rx"]
    assert metres(tx["corner_radius"]) == 0 and "lead_gap" not in tx | rx  # the closed forms'
    return {
        "name": data["design"]["name"], "body": metres(data["body"]["length"]),
        "distance": metres(data["layout"]["tx_rx_distance"]),
        "positions": [metres(u["position"]) for u in data["units"]],
        "tx": tx, "rx": rx,
        "tx_form": winding(metres(tx["length"]), metres(tx["width"]), tx["turns"],
                           metres(tx["pitch"]), tx["winding"] == "planar"),
        "rx_form": winding(metres(rx["outer"]), metres(rx["outer"]), rx["turns"],
                           metres(rx["pitch"]), rx.get("winding", "planar") == "planar"),
    }


def drawn(ax, colour) -> list[np.ndarray]:
    """The polylines of one colour in a panel, in m: (n, 2) each."""
    return [np.column_stack(line.get_data()) / 100 for line in ax.get_lines()
            if line.get_color() == colour]


def polyline(points) -> dict:
    """The wire length, vertex count and winding angle about the centre of a drawn path
    (the top view's x, y; z from the side view when given: (n, 3))."""
    points = np.asarray(points, dtype=float)
    centred = points[:, :2] - (points[:, :2].max(axis=0) + points[:, :2].min(axis=0)) / 2
    angle = np.unwrap(np.arctan2(centred[:, 1], centred[:, 0]))
    return {"wire_length": np.linalg.norm(np.diff(points, axis=0), axis=1).sum(),
            "points": len(points), "segments": len(points) - 1,
            "winding_angle": angle[-1] - angle[0]}


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) [pixels] from a PNG's IHDR chunk."""
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


@pytest.mark.parametrize("name", ["kanada2025.toml", "examples/short_three_turn.toml"])
def test_the_drawing_shows_the_design_files_coils(name, tmp_path, capsys, monkeypatch):
    """kanada2025: a stacked 2-turn TX; short_three_turn: a planar 3-turn TX, no drive loop."""
    import wptskin.report.figure_files as figure_files

    path = ROOT / "coil_designs" / name
    want = design_numbers(path)
    figures = []
    save = figure_files.save_figure
    monkeypatch.setattr(figure_files, "save_figure",
                        lambda fig, *a, **k: figures.append(fig) or save(fig, *a, **k))
    out = tmp_path / "g.png"
    assert main(["geometry", str(path), "-o", str(out), "--dpi", "40"]) == 0
    assert capsys.readouterr().out.strip() == f"wrote {out}"
    assert png_size(out) == (11 * 40, 7.5 * 40)  # the 11 x 7.5 in figure at --dpi
    assert main(["geometry", str(path), "-o", str(out), "--json", "--dpi", "40"]) == 0
    assert json.loads(capsys.readouterr().out) == {"design": want["name"], "output": str(out)}

    top, side, detail, section = figures[-1].axes
    tx, rx, form = want["tx"], want["rx"], want["tx_form"]
    # (a) + (b): the TX in 3-D from its top (x, y) and side (x, z) views
    (tx_top,), (tx_side,) = drawn(top, TX_COLOUR), drawn(side, TX_COLOUR)
    np.testing.assert_array_equal(tx_top[:, 0], tx_side[:, 0])
    helix = np.column_stack([tx_top, tx_side[:, 1]])
    got = polyline(helix)
    assert got["points"] == form["points"] and got["segments"] == form["segments"]
    assert got["wire_length"] == pytest.approx(form["wire_length"], rel=RTOL)
    assert got["winding_angle"] == pytest.approx(form["winding_angle"], rel=RTOL)
    assert math.ceil(got["winding_angle"] / (2 * math.pi)) == tx["turns"]
    np.testing.assert_allclose(np.ptp(helix[:, :2], axis=0), form["outer"], rtol=RTOL)
    np.testing.assert_allclose(sorted(set(np.round(helix[:, 2], 12))), form["heights"],
                               rtol=RTOL, atol=1e-15)
    inner = helix[-form["points"] // tx["turns"]:, :2]  # the last ring's six vertices
    np.testing.assert_allclose(np.ptp(inner, axis=0), form["inner"], rtol=RTOL)
    if tx["winding"] == "stacked":  # the pitch is the step between the turns' heights
        assert np.diff(form["heights"]) == pytest.approx(metres(tx["pitch"]), rel=RTOL)
    else:  # the pitch is the step between the rings' -x sides
        starts = helix[::form["points"] // tx["turns"], 0]
        np.testing.assert_allclose(np.diff(starts), metres(tx["pitch"]), rtol=RTOL)
    # (a) + (b): one RX per unit, centred at its position less half the body, below the TX
    rx_form = want["rx_form"]
    rx_top, rx_side = drawn(top, RX_COLOUR), drawn(side, RX_COLOUR)
    assert len(rx_top) == len(rx_side) == len(want["positions"])
    for position, coil, height in zip(want["positions"], rx_top, rx_side, strict=True):
        centre = (coil.max(axis=0) + coil.min(axis=0)) / 2
        assert centre[0] == pytest.approx(position - want["body"] / 2, rel=RTOL)
        assert centre[1] == pytest.approx(0.0, abs=1e-15)
        np.testing.assert_allclose(height[:, 1], -want["distance"], rtol=RTOL)
    # (c): the RX spiral alone
    (spiral,) = drawn(detail, RX_COLOUR)
    got = polyline(spiral)
    assert (got["points"], got["segments"]) == (rx_form["points"], rx_form["segments"])
    assert got["wire_length"] == pytest.approx(rx_form["wire_length"], rel=RTOL)
    assert got["winding_angle"] == pytest.approx(rx_form["winding_angle"], rel=RTOL)
    np.testing.assert_allclose(np.ptp(spiral, axis=0), rx_form["outer"], rtol=RTOL)
    np.testing.assert_allclose(np.ptp(spiral[-6:], axis=0), rx_form["inner"], rtol=RTOL)
    # the printed labels: the file's turns, pitch and sizes, as the file writes them
    assert side.get_title(loc="left") == (
        f"(b) side view: TX {tx['turns']} turns {tx['winding']}, pitch {tx['pitch']}")
    assert detail.get_title(loc="left") == (
        f"(c) RX: {rx['turns']} turns, pitch {rx['pitch']}, {rx['winding']}")
    labels = {t.get_text() for ax in (top, side, detail, section) for t in ax.texts}
    assert {f"TX length {tx['length']}", f"width {tx['width']}", rx["outer"]} <= labels
    distance_mm = f"{want['distance'] * 1000:g} mm"
    assert sum(label == distance_mm for label in labels) == 1  # (b) and (d): one text
    assert sum(t.get_text() == distance_mm for ax in (side, section) for t in ax.texts) == 2

"""The Neumann sums of large coils run in chunks of rows and report progress (issue 19
point 5: a 10,000-turn TX spent 7 minutes in one call without a word), and give the same
numbers as the one-call kernels."""

import numpy as np
import pytest

import wptskin.em.inductance as inductance
from wptskin.constants import MU0
from wptskin.em import _arcs, _segments, external_inductance, inductance_matrix
from wptskin.geometry import rectangular_helix, square_spiral


class _Recorder:
    """Stands in for :func:`wptskin.runtime.progress.progress`: keeps every bar's updates."""

    def __init__(self):
        self.bars = []

    def __call__(self, iterable, desc, unit="step", total=None, **kwargs):
        bar = {"desc": desc, "unit": unit, "total": total, "updates": [], "closed": False}
        self.bars.append(bar)

        class Bar:
            def update(self, n=1):
                bar["updates"].append(n)

            def close(self):
                bar["closed"] = True

        return Bar()


def _expected_chunks(counts, per_chunk):
    """Pairs of each chunk, written out row by row: a row opens a chunk when the pairs
    before it have passed the next multiple of ``per_chunk``."""
    chunks, before, block = [], 0, None
    for c in counts:
        if before // per_chunk != block:
            chunks.append(0)
            block = before // per_chunk
        chunks[-1] += c
        before += c
    return chunks


@pytest.fixture()
def chunked(monkeypatch):
    """Every Neumann sum chunked, 5,000 pairs a chunk; returns the progress recorder."""
    recorder = _Recorder()
    monkeypatch.setattr(inductance, "CHUNK_PAIRS", 0)
    monkeypatch.setattr(inductance, "PAIRS_PER_CHUNK", 5_000)
    monkeypatch.setattr(inductance, "progress", recorder)
    return recorder


def test_the_shipped_design_is_one_call_with_the_same_bits(kanada, monkeypatch):
    def no_bar(*args, **kwargs):
        raise AssertionError("a progress bar for a small sum")

    monkeypatch.setattr(inductance, "progress", no_bar)
    for f in kanada.coils():
        a2 = f.wire_radius**2
        lines, arcs = f.line_segments, f.arc_rows
        assert len(lines) * (len(lines) + 1) // 2 < inductance.CHUNK_PAIRS
        whole = MU0 / (4 * np.pi) * (_segments.neumann_self_sum(lines, f.wire_radius)
                                     + 2 * _arcs.arcs_lines_sum(arcs, lines, a2)
                                     + _arcs.arcs_self_sum(arcs, a2))
        assert external_inductance(f) == whole  # bit for bit: the one-call kernels
    tx, rx = kanada.coils()[:2]
    assert inductance.mutual_inductance(tx, rx) == MU0 / (4 * np.pi) * _segments.neumann_sum(
        tx.line_segments, rx.line_segments)  # neither has arcs


def test_chunked_sums_equal_the_one_call_sums(chunked):
    # each chunk carries the running total into the next, so the terms add in the same
    # order as in one call: equal to the last bit (far inside the 1e-13 asked for)
    rounded = rectangular_helix(0.1, 0.04, 12, 3e-3, 1e-3, corner_radius=5e-3)  # with arcs
    assert len(rounded.arc_rows) > 0
    whole = MU0 / (4 * np.pi) * (
        _segments.neumann_self_sum(rounded.line_segments, rounded.wire_radius)
        + 2 * _arcs.arcs_lines_sum(rounded.arc_rows, rounded.line_segments, 1e-6)
        + _arcs.arcs_self_sum(rounded.arc_rows, 1e-6))
    value = external_inductance(rounded)
    assert chunked.bars and value == whole
    assert abs(value - whole) <= 1e-13 * abs(whole)


def test_chunked_matrix_is_the_same(kanada, monkeypatch):
    coils = kanada.coils()
    quiet = inductance_matrix(coils, 6.78e6)
    recorder = _Recorder()
    monkeypatch.setattr(inductance, "CHUNK_PAIRS", 0)
    monkeypatch.setattr(inductance, "PAIRS_PER_CHUNK", 300)
    monkeypatch.setattr(inductance, "progress", recorder)
    assert np.array_equal(inductance_matrix(coils, 6.78e6), quiet)
    # a bar for each of the 5 self-inductances and each near pair the closed forms take
    assert len(recorder.bars) >= len(coils)


def test_progress_counts_every_pair_once(chunked):
    coil = rectangular_helix(0.1, 0.04, 35, 3e-3, 1e-3)  # 209 segments, no arcs
    n = len(coil.line_segments)
    value = external_inductance(coil)
    (bar,) = chunked.bars
    total = n * (n + 1) // 2
    assert bar["unit"] == "pair" and bar["total"] == total and bar["closed"]
    assert sum(bar["updates"]) == total  # the final count is the total
    # row i holds n - i pairs; 5,000 pairs a chunk
    assert bar["updates"] == _expected_chunks(list(range(n, 0, -1)), 5_000)
    assert total > 5_000 and len(bar["updates"]) > 1
    assert value == MU0 / (4 * np.pi) * _segments.neumann_self_sum(coil.line_segments,
                                                                   coil.wire_radius)


def test_progress_of_a_mutual_sum_with_arcs(chunked):
    a = rectangular_helix(0.1, 0.04, 3, 3e-3, 1e-3, corner_radius=5e-3)
    b = square_spiral("4 cm", 4, "0.6 mm", "0.25 mm").translated([0.0, 0.0, 0.01])
    inductance.mutual_inductance(a, b)
    (bar,) = chunked.bars
    la, lb, ka = len(a.line_segments), len(b.line_segments), len(a.arc_rows)
    assert len(b.arc_rows) == 0 and ka > 0
    assert bar["total"] == la * lb + ka * lb  # lines x lines, arcs of a x lines of b
    assert sum(bar["updates"]) == bar["total"] and len(bar["updates"]) >= 2
    assert bar["updates"] == (_expected_chunks([lb] * la, 5_000)
                              + _expected_chunks([lb] * ka, 5_000))


def test_the_chunks_depend_on_the_size_alone(chunked):
    coil = rectangular_helix(0.1, 0.04, 8, 3e-3, 1e-3)
    first = external_inductance(coil)
    again = external_inductance(rectangular_helix(0.1, 0.04, 8, 3e-3, 1e-3))
    assert first == again
    assert chunked.bars[0]["updates"] == chunked.bars[1]["updates"]


def test_the_bar_shows_on_a_terminal(monkeypatch, terminal):
    monkeypatch.setattr(inductance, "CHUNK_PAIRS", 0)
    monkeypatch.setattr(inductance, "PAIRS_PER_CHUNK", 100)
    coil = rectangular_helix(0.1, 0.04, 4, 3e-3, 1e-3)
    quiet = external_inductance(coil)  # no terminal: no bar, the same chunks
    shown = terminal()
    assert external_inductance(rectangular_helix(0.1, 0.04, 4, 3e-3, 1e-3)) == quiet
    assert "inductance of TX" in shown.getvalue() and "pair" in shown.getvalue()

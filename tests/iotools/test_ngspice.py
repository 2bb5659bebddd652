"""Tests of wptskin.iotools.ngspice: argument checks, an RC step response, failures.

The argument checks run without ngspice; the rest skip when ngspice is not installed.
"""

from __future__ import annotations

import math
import tempfile

import numpy as np
import pytest

from wptskin.errors import InputError, WptskinError
from wptskin.iotools.ngspice import ngspice_available, run_ngspice

needs_ngspice = pytest.mark.skipif(not ngspice_available(), reason="ngspice is not installed")

R = 1e3  # ohm
C = 1e-9  # F
TAU = R * C  # 1 us
RC_NETLIST = "\n".join([
    "rc discharge",
    "Vsense out x 0",
    f"R1 x 0 {R}",
    f"C1 out 0 {C} IC=1",
    # step and largest time step tau / 100, five time constants, from the IC (uic)
    f".tran {TAU / 100} {5 * TAU} 0 {TAU / 100} uic",
    ".end",
])


@pytest.mark.parametrize("vectors", [[], ["v(out) v(in)"], [""], "v(out)", [3]])
def test_bad_vectors_are_refused(vectors):
    with pytest.raises(InputError, match="`vectors` must be"):
        run_ngspice(RC_NETLIST, vectors)


def test_netlist_with_its_own_control_block_is_refused():
    netlist = RC_NETLIST.replace(".end", ".control\nrun\n.endc\n.end")
    with pytest.raises(InputError, match="`netlist` must not contain a .control block"):
        run_ngspice(netlist, ["v(out)"])


@pytest.mark.parametrize("netlist", ["", "   ", None])
def test_empty_netlist_is_refused(netlist):
    with pytest.raises(InputError, match="`netlist` must be a non-empty string"):
        run_ngspice(netlist, ["v(out)"])


@pytest.mark.parametrize("timeout", [0, -1.0, math.nan, "10"])
def test_bad_timeout_is_refused(timeout):
    with pytest.raises(InputError, match="`timeout` must be a positive time"):
        run_ngspice(RC_NETLIST, ["v(out)"], timeout=timeout)


def test_available_is_a_cached_bool():
    assert ngspice_available() is ngspice_available()
    assert isinstance(ngspice_available(), bool)


@needs_ngspice
def test_rc_discharge_matches_the_closed_form():
    out = run_ngspice(RC_NETLIST, ["v(out)", "i(vsense)"])
    t = out["time"]
    assert set(out) == {"time", "v(out)", "i(vsense)"}
    assert 0 <= t[0] < TAU / 100
    assert t[-1] == pytest.approx(5 * TAU, rel=1e-9, abs=0)
    assert len(t) > 400
    # rtol 1e-3: the trapezoidal rule with h = tau / 100 has a local error of about
    # (h / tau)^3 / 12 per step, a relative error of ~ (t / tau) (h / tau)^2 / 12 < 5e-5 at
    # t = 5 tau; ngspice's step control (reltol 1e-3) may take longer steps than h only
    # where it does not matter. 1e-3 leaves a margin of 20 for that.
    expected = np.exp(-t / TAU)
    assert out["v(out)"] == pytest.approx(expected, rel=1e-3, abs=0)
    # the resistor carries v / R (ngspice's i(vsense) flows from its + node to its - node)
    assert out["i(vsense)"] == pytest.approx(out["v(out)"] / R, rel=1e-9, abs=1e-15)


@needs_ngspice
def test_netlist_without_end_line_runs():
    out = run_ngspice(RC_NETLIST.replace("\n.end", ""), ["v(out)"])
    assert out["v(out)"][-1] == pytest.approx(math.exp(-5), rel=1e-3, abs=0)


@needs_ngspice
def test_no_files_are_left_behind(monkeypatch, tmp_path):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    run_ngspice(RC_NETLIST, ["v(out)"])
    with pytest.raises(WptskinError):
        run_ngspice(RC_NETLIST, ["v(nowhere)"])
    assert list(tmp_path.iterdir()) == []


@needs_ngspice
def test_missing_vector_raises_with_ngspice_output():
    with pytest.raises(WptskinError, match="no such vector") as info:
        run_ngspice(RC_NETLIST, ["v(out)", "v(nowhere)"])
    assert "Last output" in str(info.value)


@needs_ngspice
def test_bad_netlist_raises():
    netlist = RC_NETLIST.replace(f"R1 x 0 {R}", "R1 x 0 {undefined_parameter}")
    with pytest.raises(WptskinError, match="ngspice must"):
        run_ngspice(netlist, ["v(out)"])


@needs_ngspice
def test_timeout_raises():
    # a billion-step transient cannot finish in 0.2 s
    netlist = RC_NETLIST.replace(f".tran {TAU / 100} {5 * TAU} 0 {TAU / 100} uic",
                                 ".tran 1e-15 1 0 1e-15 uic")
    with pytest.raises(WptskinError, match="timed out"):
        run_ngspice(netlist, ["v(out)"], timeout=0.2)

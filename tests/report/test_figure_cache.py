"""The key of a figure's rendering: the same for the same figure, in any process."""

import subprocess
import sys

import numpy as np
from matplotlib.figure import Figure

from wptskin.report.figure_cache import figure_pickle, read_rendering, rendering_key

BUILD = """
import numpy as np
from matplotlib.figure import Figure
fig = Figure(figsize=(4, 3), layout="constrained")
ax = fig.add_subplot()
ax.plot(np.linspace(0, 1, 50), np.linspace(0, 1, 50) ** 2, label="k")
twin = ax.twinx()
twin.semilogy([0, 1], [1, 100])
ax.set(title="k against s", xlabel="s [m]")
ax.legend()
"""


def key_of(figure, dpi):
    return rendering_key(figure_pickle(figure), dpi)


def build(y_end=1.0):
    space = {}
    exec(BUILD, space)  # noqa: S102 - the test's own figure, built as the subprocess does
    if y_end != 1.0:
        space["ax"].lines[0].set_ydata(np.linspace(0, y_end, 50) ** 2)
    return space["fig"]


def test_the_same_figure_has_the_same_key_here_and_in_another_process(monkeypatch):
    key = key_of(build(), 110)
    assert key is not None and key == key_of(build(), 110)
    code = BUILD + ("from wptskin.report.figure_cache import figure_pickle, rendering_key\n"
                    "print(rendering_key(figure_pickle(fig), 110)[1])")
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert other.returncode == 0, other.stderr
    assert other.stdout.strip() == key[1]  # the transforms' ids numbered, not kept


def test_any_change_gives_another_key(monkeypatch):
    key = key_of(build(), 110)
    assert key_of(build(1.0 + 1e-15), 110) != key  # one value, one ulp off
    assert key_of(build(), 220) != key
    changed = build()
    changed.axes[0].set_xlabel("s [cm]")
    assert key_of(changed, 110) != key


def test_no_key_without_the_cache_or_for_a_figure_that_cannot_be_pickled(monkeypatch):
    fig = Figure()
    fig.unpicklable = lambda: None
    assert key_of(fig, 110) is None and read_rendering(None) is None
    monkeypatch.setenv("WPTSKIN_CACHE", "0")
    assert key_of(build(), 110) is None

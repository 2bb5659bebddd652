import pytest

from wptskin.sweep import cartesian, run_sweep

# The 8-case grid of the run and checkpoint tests; the subprocess of the resume test
# builds the same one from this text.
GRID8 = '{"tx.width": ["2 cm", "3 cm", "4 cm", "5 cm"], "tx_rx_distance": ["0.5 cm", "1 cm"]}'


@pytest.fixture(scope="session")
def design(kanada):
    """The paper's design (the root conftest's ``kanada``)."""
    return kanada


@pytest.fixture(scope="session")
def grid8_text():
    return GRID8


@pytest.fixture(scope="session")
def grid8():
    return cartesian(eval(GRID8))


@pytest.fixture(scope="session")
def serial8(design, grid8):
    """The uninterrupted, in-process reference run of the 8-case grid."""
    return run_sweep(design, grid8, workers=1, progress=False)

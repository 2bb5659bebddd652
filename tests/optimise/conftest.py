from pathlib import Path

import pytest

from wptskin.iotools import read_design

ROOT = Path(__file__).parents[2]
KANADA = ROOT / "coil_designs" / "kanada2025.toml"


@pytest.fixture(scope="session")
def design():
    return read_design(KANADA)

import pytest

from wptskin.errors import InputError, UnitError
from wptskin.geometry import ALUMINIUM, COPPER, GALINSTAN, MATERIALS, STAINLESS_304, Conductor
from wptskin.geometry import conductor as lookup


def test_builtin_values():
    # Conductivities at 20 degC from the sources in the module docstring; galinstan is the
    # physical 3.46e6 S/m, not the paper's misprinted 3.4e7.
    assert COPPER.conductivity == 5.80e7
    assert ALUMINIUM.conductivity == 3.77e7
    assert STAINLESS_304.conductivity == 1.39e6
    assert GALINSTAN.conductivity == 3.46e6
    assert all(m.relative_permeability == 1.0 for m in MATERIALS.values())


@pytest.mark.parametrize("name, material", [
    ("copper", COPPER), ("Copper", COPPER), ("aluminum", ALUMINIUM), ("ss304", STAINLESS_304),
    ("stainless steel 304", STAINLESS_304), ("GALINSTAN", GALINSTAN)])
def test_lookup_by_name(name, material):
    assert lookup(name) is material


def test_user_defined():
    brass = Conductor("brass", conductivity="15 MS/m")
    assert brass.conductivity == pytest.approx(1.5e7)
    assert lookup(brass) is brass
    assert lookup("Brass", {"brass": brass}) is brass


def test_unknown_lists_names():
    with pytest.raises(InputError, match="'copper', 'aluminium', 'stainless_304', 'galinstan'"
                                         "; got 'gold'"):
        lookup("gold")


@pytest.mark.parametrize("kwargs, error, message", [
    ({"name": "", "conductivity": 1e7}, InputError, "`name` must be a non-empty string"),
    ({"name": "x", "conductivity": 0.0}, InputError, "`conductivity` must be a positive"),
    ({"name": "x", "conductivity": "1e7 m"}, UnitError, "`conductivity` must be a conductivity"),
    ({"name": "x", "conductivity": 1e7, "relative_permeability": 0.5}, InputError,
     "`relative_permeability` must be at least 1"),
])
def test_bad_conductor(kwargs, error, message):
    with pytest.raises(error, match=message):
        Conductor(**kwargs)

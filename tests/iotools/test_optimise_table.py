import pytest

from wptskin.errors import InputError
from wptskin.iotools import parse_design

TABLE = """
[optimise]
objective = "link_efficiency"
method = "local"
seed = 3
[optimise.parameters]
"tx.width" = ["2 cm", "8 cm"]
"tx.turns" = [1, 4]
[optimise.constraints]
max_mass = "50 g"
ism_band = true
"""


@pytest.fixture(scope="module")
def parse(kanada_path):
    """``parse(text)``: the paper's design without its [optimise] table, plus ``text``."""
    base = kanada_path.read_text().split("\n# ---- optimisation")[0]

    def read(text):
        return parse_design(base + text, path="d.toml")

    return read


def test_table_is_kept_as_written(parse):
    spec = parse(TABLE).optimise
    assert spec.objective == "link_efficiency" and spec.method == "local" and spec.seed == 3
    assert spec.parameters == {"tx.width": ("2 cm", "8 cm"), "tx.turns": (1, 4)}
    assert spec.constraints == {"max_mass": "50 g", "ism_band": True}
    assert (spec.maxiter, spec.popsize, spec.pareto, spec.samples) == (20, 8, None, 32)
    assert parse("").optimise is None


@pytest.mark.parametrize("old, new, match", [
    ('"tx.width" = ["2 cm", "8 cm"]', '"tx.width" = ["2 cm"]',
     r"`optimise.parameters.tx.width` must be an array of exactly 2"),
    ('method = "local"', 'method = "annealing"', r"`optimise.method` must be one of"),
    ('seed = 3', 'seed = -1', r"`optimise.seed` must be a positive whole number"),
    ('objective = "link_efficiency"\n', '', r"`optimise` must have the key `objective`"),
    ('max_mass = "50 g"', 'max_mass = [1]', r"`optimise.constraints.max_mass` must be one"),
])
def test_errors_name_the_key_and_line(old, new, match, parse):
    text = TABLE.replace(old, new)
    with pytest.raises(InputError, match=match) as info:
        parse(text)
    assert info.value.path == "d.toml" and info.value.line is not None

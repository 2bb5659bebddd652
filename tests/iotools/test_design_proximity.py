"""The design's proximity-effect model: design.proximity in files, Design, and the link."""

import dataclasses

import numpy as np
import pytest

from wptskin.em import ac_resistance
from wptskin.errors import InputError
from wptskin.iotools import parse_design
from wptskin.link import Link, coil_parameters

FREQUENCY = 'frequency = "6.78 MHz"'


def test_default_is_exact_and_the_link_uses_the_chosen_model(kanada, kanada_link):
    # The link's R of every coil is ac_resistance with the design's model, to rounding
    # (the same call; rtol 1e-14); "none" is the skin effect the coil table shows beside it.
    assert kanada.proximity == "exact"
    for model in ("exact", "ferreira", "none"):
        d = dataclasses.replace(kanada, proximity=model)
        link = Link.from_design(d)
        r = link.resistance(d.frequency)[0]
        expected = [ac_resistance(c, d.frequency, model) for c in link.coils]
        np.testing.assert_allclose(r, expected, rtol=1e-14)
    params = coil_parameters(kanada)
    np.testing.assert_allclose(params.skin_resistance,
                               [ac_resistance(c, kanada.frequency, "none")
                                for c in kanada_link.coils], rtol=1e-14)
    assert np.all(params.resistance > params.skin_resistance)


def test_design_file_key(kanada_path):
    original = kanada_path.read_text(encoding="utf-8")
    text = original.replace(FREQUENCY, FREQUENCY + '\nproximity = "ferreira"', 1)
    assert parse_design(text).proximity == "ferreira"
    bad = original.replace(FREQUENCY, FREQUENCY + '\nproximity = "Ferreira"', 1)
    with pytest.raises(InputError, match=r"`design.proximity` must be one of 'exact', "
                                         r"'ferreira', 'none'; got 'Ferreira'") as info:
        parse_design(bad, "bad.toml")
    line = next(i for i, t in enumerate(bad.splitlines(), 1) if "Ferreira" in t)
    assert info.value.line == line


def test_design_rejects_an_unknown_model(kanada):
    with pytest.raises(InputError, match=r"`proximity` must be one of 'exact', 'ferreira', "
                                         r"'none'; got True"):
        dataclasses.replace(kanada, proximity=True)


def test_the_design_layer_repeats_the_models_of_em():
    # wptskin.design may not import wptskin.em (the architecture test), so it repeats the
    # tuple; both must name the same models in the same order.
    from wptskin import design
    from wptskin.em import resistance

    assert design.PROXIMITY_MODELS == resistance.PROXIMITY_MODELS

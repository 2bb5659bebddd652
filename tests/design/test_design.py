import pytest

from wptskin.design import Design, JointUnit, Winding
from wptskin.errors import InputError
from wptskin.geometry import COPPER, GALINSTAN


def tx(**kw):
    args = {"length": 0.55, "width": 0.04, "turns": 2, "pitch": 0.003, "wire_radius": 1e-3,
            "winding": "stacked", "conductor": GALINSTAN, **kw}
    return Winding(**args)


RX = Winding(length=0.04, width=0.04, turns=4, pitch=0.0006, wire_radius=0.25e-3,
             winding="planar", conductor=COPPER)


def design(**kw):
    args = {"name": "d", "frequency": 6.78e6, "body_length": 0.6, "tx": tx(), "rx": RX,
            "units": [JointUnit(name="a", position=0.2), JointUnit(name="b", position=0.4)],
            "tx_rx_distance": 0.01, **kw}
    return Design(**args)


def test_coils_one_tx_and_one_rx_per_unit():
    coils = design().coils()
    assert [c.name for c in coils] == ["TX", "RX a", "RX b"]
    assert isinstance(design().units, tuple)


def test_winding_checks_its_parameters_together():
    with pytest.raises(InputError, match="`winding` must be one of 'stacked', 'planar'"):
        tx(winding="helical")
    with pytest.raises(InputError, match="`pitch` must be at least two wire radii"):
        tx(pitch=1e-3)


@pytest.mark.parametrize("kwargs, message", [
    ({"frequency": 0.0}, "`frequency` must be a positive frequency"),
    ({"body_length": -1.0}, "`body_length` must be a positive length"),
    ({"tx_rx_distance": 1.2e-3}, r"`tx_rx_distance` must exceed the sum of the TX and RX wire "
                                 r"radii \(0.00125 m\)"),
    ({"units": [JointUnit(name="a", position=0.01)]},
     "`position` of unit 'a' must keep its RX on the body"),
    ({"units": [JointUnit(name="a", position=0.2), JointUnit(name="a", position=0.4)]},
     "`units` must have distinct names"),
    ({"units": [JointUnit(name="a", position=0.2), JointUnit(name="b", position=0.21)]},
     "`position` of unit 'b' must be at least one RX length"),
])
def test_design_bad_input(kwargs, message):
    with pytest.raises(InputError, match=message):
        design(**kwargs)

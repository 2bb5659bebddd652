"""Analytic test objectives (module level, so that they pickle by reference)."""

STATE = {"calls": 0, "interrupt_at": None}


class StopRunError(Exception):
    pass


def bowl(design):
    """Maximum 0 at tx.width = 3.7 cm, distance = 1.2 cm, tx.turns = 3."""
    return -(((design.tx.width - 0.037) / 0.01) ** 2
             + ((design.tx_rx_distance - 0.012) / 0.005) ** 2
             + 0.1 * (design.tx.turns - 3) ** 2)


def counted_bowl(design):
    """bowl, counting its calls, raising StopRunError at STATE["interrupt_at"] calls."""
    STATE["calls"] += 1
    if STATE["interrupt_at"] is not None and STATE["calls"] >= STATE["interrupt_at"]:
        raise StopRunError
    return bowl(design)


def width(design):
    """The TX width [m]: grows with the conductor mass."""
    return design.tx.width

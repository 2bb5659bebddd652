"""The power chain from the DC supply to each joint unit.

- :mod:`~wptskin.power.budget`: the operating point (amplifier, link, rectifier,
  regulator) and its budget;
- :mod:`~wptskin.power.gait`: the budget over a gait, posture by posture;
- :mod:`~wptskin.power.spice`: the same chain checked in ngspice.
"""

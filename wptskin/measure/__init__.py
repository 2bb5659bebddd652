"""Measurements and the model side by side: extraction, port matrices, ingest, calibration.

- :mod:`~wptskin.measure.extract`: R, L, M, k and Q from measured impedance matrices
  (one port, two ports) and their values at the design frequency;
- :mod:`~wptskin.measure.results`: the records extraction returns;
- :mod:`~wptskin.measure.impedance_data`: impedance data checked, reactance zero
  crossings, a port's effective L, R, Q;
- :mod:`~wptskin.measure.resonance`: the series R-L-C fit, series resonances and the
  series capacitor taken out of a port;
- :mod:`~wptskin.measure.ports`: the impedance matrix a VNA sees at a link's ports;
- :mod:`~wptskin.measure.ingest`: a Touchstone file with its sidecar, extracted and
  compared with the model;
- :mod:`~wptskin.measure.calibrate`: fitting the model's parameters to measurements;
- :mod:`~wptskin.measure.geometry_fit`: fitting the coils' geometry;
- :mod:`~wptskin.measure.synthetic`: synthetic measurements from the model, labelled so.
"""

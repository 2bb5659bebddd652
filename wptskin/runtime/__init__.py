"""What running the model needs besides the physics: a disk cache, worker pools, progress.

- :mod:`~wptskin.runtime.cache`: results kept on disk, keyed by what they depend on;
- :mod:`~wptskin.runtime.pool`: the multiprocessing context for worker processes;
- :mod:`~wptskin.runtime.progress`: progress bars on stderr.
"""

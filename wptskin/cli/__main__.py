"""``python -m wptskin.cli``: the command line tool."""

from wptskin.cli import entry

entry()

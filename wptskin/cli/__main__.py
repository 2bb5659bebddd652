"""``python -m wptskin.cli``: the command line tool."""

import sys

from wptskin.cli import main

sys.exit(main())

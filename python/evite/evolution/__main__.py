"""``python -m evite.evolution evolve ...``."""

import sys

from evite.evolution.cli import main

sys.exit(main())

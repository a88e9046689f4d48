"""``python -m evite.evolution evolve ...``: the package CLI's ``evolve`` on its own."""

import argparse
import sys

from evite.cli import run
from evite.evolution.cli import add_evolve_parser

parser = argparse.ArgumentParser(prog="python -m evite.evolution")
add_evolve_parser(parser.add_subparsers(dest="command", required=True))
sys.exit(run(parser.parse_args()))

"""The paper's experiment (its §4; docs/experiment.md): every (arena, method, run) of phase 2 after phase 1, and
what they give.

The whole reproduction (Table 1, Fig. 2, Fig. 3, significance tests), its report and replay pages, and the screen
of readings. Phase 2 itself (the discretisation, the EvITE controller and its table files, one run of a method in
an arena) is ``evite.phase2``; its names are handed on here too. docs/experiment.md and docs/fidelity.md describe
them.
"""

from evite._core import CONTROLLER_MODES, TABLE_FORMAT_VERSION, Controller, controller_seed
from evite.phase2.discretise import (Discretisation, discretise, ensure_discretisation, load_discretisation,
                                     save_discretisation)
from evite.phase2.explore import (fill_from_archive, load_table_file, make_controller, method_controller,
                                  run_controller, run_table_file, write_table_file)
from evite.experiment.reproduce import reproduce
from evite.experiment.screen import run_screen

__all__ = [
    "CONTROLLER_MODES", "TABLE_FORMAT_VERSION", "Controller", "Discretisation", "controller_seed", "discretise",
    "ensure_discretisation", "fill_from_archive", "load_discretisation", "load_table_file", "make_controller",
    "method_controller", "reproduce", "run_controller", "run_screen", "run_table_file", "save_discretisation",
    "write_table_file",
]

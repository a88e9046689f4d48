"""Phase 2 and the paper's experiment.

The k-means discretisation of a phase-1 archive, the EvITE controller
(``Controller``, the C++ controller itself, and its table files), one run of a
method in an arena, the whole reproduction (Table 1, Fig. 2, Fig. 3,
significance tests) and the screen of readings. docs/experiment.md and
docs/fidelity.md describe them.
"""

from evite._core import CONTROLLER_MODES, TABLE_FORMAT_VERSION, Controller, controller_seed
from evite.experiment.discretise import (Discretisation, discretise, ensure_discretisation, load_discretisation,
                                         save_discretisation)
from evite.experiment.explore import (fill_from_archive, load_table_file, make_controller, method_controller,
                                      run_controller, run_table_file, write_table_file)
from evite.experiment.reproduce import reproduce
from evite.experiment.screen import run_screen

__all__ = [
    "CONTROLLER_MODES", "TABLE_FORMAT_VERSION", "Controller", "Discretisation", "controller_seed", "discretise",
    "ensure_discretisation", "fill_from_archive", "load_discretisation", "load_table_file", "make_controller",
    "method_controller", "reproduce", "run_controller", "run_screen", "run_table_file", "save_discretisation",
    "write_table_file",
]

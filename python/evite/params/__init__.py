"""The configuration tree: every parameter of a run, declared once.

A run is decided by one :class:`Config`: the top-level ``seed`` and five
sections, ``sim`` (the robot and its world), ``phase1`` (the evolution),
``clusters`` (the ε-clustering of phase 1 and the k-means discretisation of
phase 2), ``phase2`` (the EvITE controller) and ``experiment`` (arenas,
methods, runs). Each field is declared once, with its default, unit, range and
one-line meaning; where the C++ core has the default, it comes from
``_core.defaults()`` rather than being typed again. From this one declaration
come the checks, the TOML files every run folder holds (``config.toml``,
which reruns the run), the command-line flags and the dotted names that
``evite sweep`` takes.

How a run is carried out (executor, workers, progress bars, output folder) is
not part of the tree: the same tree gives the same bytes on any executor.

The package's modules: ``spec`` (what is known of a field, and its checks),
``tree`` (the sections and the whole tree), ``readings`` (presets and
readings), ``tomlfile`` (config.toml) and ``flags`` (the command line); their
public names are all here.
"""

from evite.params.flags import (add_config_flag, add_fitness_flags, add_flags, add_method_param_flag, base_of_args,
                                config_from_args, flag, flag_values, help_text, section_fields)
from evite.params.readings import (ALIASES, DEFAULT_RECORD, OPEN_CHOICES, PRESETS, READING_NAMES, READINGS, preset,
                                   reading_changes, reading_name, reading_values, with_reading)
from evite.params.spec import Section, Spec, cpp_param, param
from evite.params.tomlfile import (FACTS_TABLE, TOML_FORMAT, check_listed, from_toml_text, read_facts, read_folder_config,
                                   read_toml, to_toml)
from evite.params.tree import (DISCRETISATION_FIELDS, absent_values, MEASURE_NAMES, METHODS, PRIORS, SECTIONS, ClusterParams, Config, ExperimentParams,
                               Phase1Params, Phase2Params, SimParams, cpp_values, field_kind, field_names, field_spec,
                               parse_value, walk)

__all__ = [
    "ClusterParams", "Config", "DEFAULT_RECORD", "DISCRETISATION_FIELDS", "ExperimentParams", "FACTS_TABLE", "MEASURE_NAMES", "METHODS", "OPEN_CHOICES", "PRIORS",
    "PRESETS", "Phase1Params", "Phase2Params", "READINGS", "READING_NAMES", "ALIASES", "SECTIONS", "Section", "SimParams", "Spec", "TOML_FORMAT",
    "absent_values", "add_config_flag", "add_fitness_flags", "add_flags", "add_method_param_flag", "base_of_args", "check_listed", "config_from_args",
    "cpp_param", "cpp_values", "field_kind",
    "field_names", "field_spec", "flag", "flag_values", "from_toml_text", "help_text", "param", "parse_value", "preset",
    "read_facts", "read_folder_config", "read_toml", "reading_changes", "reading_name", "reading_values", "section_fields", "to_toml", "walk",
    "with_reading",
]

"""Small functions every action and substitution uses: normalising and performing text, types."""

from ar4sim.launch.utilities.class_tools_impl import is_a, is_a_subclass, isclassinstance
from ar4sim.launch.utilities.ensure_argument_type_impl import ensure_argument_type
from ar4sim.launch.utilities.normalize_to_list_of_entities_impl import (
    normalize_to_list_of_entities,
)
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.signal_management import AsyncSafeSignalManager
from ar4sim.launch.utilities.truth import FALSE_WORDS, TRUE_WORDS, parse_truth
from ar4sim.launch.utilities.visit_all_entities_and_collect_futures_impl import (
    visit_all_entities_and_collect_futures,
)

__all__ = [
    "FALSE_WORDS",
    "TRUE_WORDS",
    "AsyncSafeSignalManager",
    "ensure_argument_type",
    "is_a",
    "is_a_subclass",
    "isclassinstance",
    "normalize_to_list_of_entities",
    "normalize_to_list_of_substitutions",
    "parse_truth",
    "perform_substitutions",
    "visit_all_entities_and_collect_futures",
]

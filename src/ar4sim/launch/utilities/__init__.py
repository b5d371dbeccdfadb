"""Small functions every action and substitution uses: normalising and performing text."""

from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.truth import FALSE_WORDS, TRUE_WORDS, parse_truth

__all__ = [
    "FALSE_WORDS",
    "TRUE_WORDS",
    "normalize_to_list_of_substitutions",
    "parse_truth",
    "perform_substitutions",
]

"""wallspec's spec layer: the YAML format, its loader and the reference semantics."""

from .errors import Location, Problem, SpecError
from .loader import load
from .model import Spec

DEFAULT_SPEC = "spec/wall_following.yaml"

__all__ = ["DEFAULT_SPEC", "Location", "Problem", "Spec", "SpecError", "load"]

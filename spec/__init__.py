"""wallspec's spec layer: the YAML format, its loader and the reference semantics."""

from wallspec import refuse_second_name

refuse_second_name(__name__, "wallspec.spec")

from .errors import Location, Problem, SpecError  # noqa: E402 (after the guard)
from .loader import load  # noqa: E402 (after the guard)
from .model import Spec  # noqa: E402 (after the guard)
from .project import DEFAULT_SPEC  # noqa: E402 (after the guard)

__all__ = ["DEFAULT_SPEC", "Location", "Problem", "Spec", "SpecError", "load"]

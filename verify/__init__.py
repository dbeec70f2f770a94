"""wallspec's verification layer: checks, conformance and firmware-in-the-loop."""

from wallspec import refuse_second_name

refuse_second_name(__name__, "wallspec.verify")

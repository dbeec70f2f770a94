"""wallspec's command line: it wires the spec, verify, codegen and sim layers together."""

__version__ = "0.1.0"

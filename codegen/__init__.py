"""wallspec's code generator: spec model -> view -> one Jinja2 emitter per target."""

__version__ = "0.1.0"
GENERATOR = f"wallspec {__version__}"

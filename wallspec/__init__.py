"""wallspec's command line: it wires the spec, verify, codegen and sim layers together."""

__version__ = "0.1.0"


def refuse_second_name(name: str, package: str) -> None:
    """Refuse a folder that pyproject.toml maps into wallspec (spec/ is wallspec.spec) imported under
    another name, such as `import spec` from the repo root: its classes would exist twice."""
    if name != package:
        raise ImportError(
            f"{name}: this folder is the package {package} — import {package} instead"
            " (install the checkout with `pip install -e .`, as `make` does)"
        )

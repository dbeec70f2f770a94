"""wallspec's code generator: spec model -> view -> one Jinja2 emitter per target."""

from wallspec import refuse_second_name

refuse_second_name(__name__, "wallspec.codegen")

__version__ = "0.1.0"
GENERATOR = f"wallspec {__version__}"

#: The generated packages' release; their version adds the spec's hash (see ``package_version``).
PACKAGE_RELEASE = "0.2.0"


def package_version(spec_sha256: str) -> str:
    """The version of the generated wheel and crate, ``0.2.0+spec.<first 12 hex of sha256>``: a
    PEP 440 local version and SemVer build metadata, so pip and cargo caches tell rule bases apart."""
    return f"{PACKAGE_RELEASE}+spec.{spec_sha256[:12]}"

"""The generated packages as a user drops them in: the Rust crate in a no_std firmware crate
with its own panic handler, `cargo package` and `cargo doc` without warnings, the `Action`
enum. (The wheel's py.typed and spec-derived version: tests/test_conformance.py.)"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import tarfile
import tomllib
from pathlib import Path

import pytest

from tests.conftest import PAPER, ROOT
from wallspec.spec import Spec
from wallspec.spec.semantics import decide as reference_decide

GENERATED = ROOT / "generated"
CRATE = GENERATED / "rust"
HAS_CARGO = shutil.which("cargo") is not None
needs_cargo = pytest.mark.skipif(not HAS_CARGO, reason="cargo is not installed")
# The version pinned by the issue, from the spec file's bytes.
SPEC_VERSION = f"0.2.0+spec.{hashlib.sha256(PAPER.read_bytes()).hexdigest()[:12]}"


def cargo(*args: str, cwd: Path, target: Path, **env: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        ["cargo", args[0], "--offline", *args[1:]],
        cwd=cwd,
        env={**os.environ, "CARGO_TARGET_DIR": str(target), **env},
        capture_output=True,
        text=True,
        check=False,
        timeout=600,
    )


def consumer(tmp_path: Path, source: str, *, features: str = "[]", crate_type: str = "staticlib") -> Path:
    """A crate depending on the generated one by path, as firmware would."""
    (tmp_path / "src").mkdir(parents=True)
    (tmp_path / "Cargo.toml").write_text(
        f"""[package]
name = "firmware"
version = "0.0.0"
edition = "2021"
publish = false

[lib]
crate-type = ["{crate_type}"]

[dependencies]
wallfollow = {{ path = "{CRATE}", features = {features} }}

[profile.dev]
panic = "abort"

[profile.release]
panic = "abort"
"""
    )
    (tmp_path / "src" / "lib.rs").write_text(source)
    return tmp_path


FIRMWARE = """#![no_std]
use wallfollow::{classify, Action, Controller};

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[no_mangle]
pub extern "C" fn firmware_step(c: &mut Controller, front: bool, left: bool, right: bool) -> i8 {
    match Action::from_code(c.step(classify(front, left, right))) {
        Some(action) => action.code(),
        None => Action::Stop.code(),
    }
}
"""


@needs_cargo
def test_a_no_std_firmware_crate_with_its_own_panic_handler_builds(tmp_path: Path) -> None:
    crate = consumer(tmp_path / "firmware", FIRMWARE)
    done = cargo("build", cwd=crate, target=tmp_path / "target")
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "target" / "debug" / "libfirmware.a").stat().st_size > 0


@needs_cargo
def test_the_panic_handler_comes_only_with_its_feature(tmp_path: Path) -> None:
    """With `panic-handler` on, the crate brings a handler: firmware's own then clashes (E0152),
    and firmware without one links."""
    clash = consumer(tmp_path / "clash", FIRMWARE, features='["panic-handler"]')
    done = cargo("build", cwd=clash, target=tmp_path / "target")
    assert done.returncode != 0 and "E0152" in done.stderr
    without = FIRMWARE.replace("#[panic_handler]\nfn panic(_: &core::panic::PanicInfo) -> ! {\n    loop {}\n}\n", "")
    assert "panic_handler" not in without
    lean = consumer(tmp_path / "lean", without, features='["panic-handler"]')
    done = cargo("build", cwd=lean, target=tmp_path / "target")
    assert done.returncode == 0, done.stderr


ENUM_PROGRAM = """use wallfollow::{decide, Action, FORWARD, LEFT, RIGHT, STOP};

pub fn report() -> std::string::String {
    let mut out = std::string::String::new();
    for action in Action::ALL {
        let code: i8 = action.into();
        assert_eq!(Action::try_from(code), Ok(action));
        out += &std::format!("{:?} {} {:?}\\n", action, code, action.motion());
    }
    assert_eq!(Action::try_from(99), Err(99));
    assert_eq!(core::mem::size_of::<Action>(), 1);
    let codes = [Action::Forward, Action::Right, Action::Left, Action::Stop].map(|a| a as i8);
    assert_eq!([FORWARD, RIGHT, LEFT, STOP], codes);
    for k in 1..=8 {
        out += &std::format!("decide {} {:?}\n", k, Action::from_code(decide(k, 1, 0)));
    }
    out
}

#[test]
fn print() {
    std::print!("{}", report());
}
"""


@needs_cargo
def test_action_enum_carries_the_spec_codes(tmp_path: Path, paper: Spec) -> None:
    crate = consumer(tmp_path / "host", ENUM_PROGRAM, features='["std"]', crate_type="rlib")
    done = cargo("test", "--quiet", "--", "--nocapture", cwd=crate, target=tmp_path / "target")
    assert done.returncode == 0, done.stderr
    lines = set(re.findall(r"^(\w+) (-?\d+) \((\S+), (\S+)\)$", done.stdout, re.M))
    expected = {(a.name.capitalize(), str(a.code), str(a.v_mps), str(a.omega_radps)) for a in paper.actions}
    assert lines == expected
    decided = dict(re.findall(r"^decide (\d) Some\((\w+)\)$", done.stdout, re.M))
    names = {a.code: a.name.capitalize() for a in paper.actions}
    assert decided == {str(k): names[reference_decide(paper, k, 1, 0)] for k in range(1, 9)}


@needs_cargo
def test_cargo_package_succeeds_without_warnings(tmp_path: Path) -> None:
    done = cargo("package", "--allow-dirty", cwd=CRATE, target=tmp_path / "target")
    assert done.returncode == 0, done.stderr
    assert "warning" not in done.stderr.lower(), done.stderr
    (crate_file,) = (tmp_path / "target" / "package").glob("*.crate")
    assert crate_file.name == f"wallfollow-{SPEC_VERSION}.crate"
    with tarfile.open(crate_file) as tar:
        names = {Path(n).relative_to(f"wallfollow-{SPEC_VERSION}").as_posix() for n in tar.getnames()}
    assert {"Cargo.toml", "README.md", "src/lib.rs"} <= names and not any(n.startswith("cdylib") for n in names)
    manifest = tomllib.loads((CRATE / "Cargo.toml").read_text())["package"]
    assert manifest["version"] == SPEC_VERSION and "publish" not in manifest


@needs_cargo
def test_cargo_doc_renders_without_warnings(tmp_path: Path) -> None:
    done = cargo("doc", "--no-deps", cwd=CRATE, target=tmp_path / "target", RUSTDOCFLAGS="-D warnings")
    assert done.returncode == 0, done.stderr
    assert "warning" not in done.stderr.lower(), done.stderr
    page = (tmp_path / "target" / "doc" / "wallfollow" / "enum.Action.html").read_text()
    assert "The discriminant is the action" in page

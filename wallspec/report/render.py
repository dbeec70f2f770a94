"""Write a collected report as report.md (CI job summary), report.html (self-contained),
junit.xml (one testcase per proof, conformance target and lap) and report.json."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import jinja2

from wallspec.codegen.writer import write_tree
from wallspec.verify.checks import PASSING

from .collect import Report, testcases

_ENV = jinja2.Environment(
    loader=jinja2.FileSystemLoader(Path(__file__).parent),
    undefined=jinja2.ChainableUndefined,
    trim_blocks=True,
    lstrip_blocks=True,
    keep_trailing_newline=True,
)
_HTML = jinja2.Environment(
    loader=jinja2.FileSystemLoader(Path(__file__).parent),
    undefined=jinja2.ChainableUndefined,
    trim_blocks=True,
    lstrip_blocks=True,
    autoescape=True,
)


def _num(value: Any) -> str:
    return "—" if value is None or (isinstance(value, float) and not math.isfinite(value)) else f"{value:.2f}"


def _pct(value: Any) -> str:
    return "—" if value is None else f"{100 * value:.0f}%"


def _cell(value: Any) -> str:
    """Markdown table cells: one line, no pipes."""
    return " ".join(str(value).split()).replace("|", "\\|")


for env in (_ENV, _HTML):
    env.filters.update(num=_num, pct=_pct, cell=_cell)
    env.globals["PASSING"] = PASSING


def summary(report: Report) -> str:
    s = report.sections
    parts = []
    checks = s["checks"]["items"]
    parts.append(f"{sum(c['status'] in PASSING for c in checks)}/{len(checks)} proofs")
    if "error" not in s.get("drift", {"error": 1}):
        parts.append("generated/ fresh" if s["drift"]["verdict"] == "pass" else "generated/ STALE")
    for name, label in (("conformance", "conformance targets"), ("laps", "laps")):
        if name in s and "error" not in s[name]:
            items = s[name]["items"]
            parts.append(f"{sum(i['verdict'] == 'pass' for i in items)}/{len(items)} {label}")
    return ", ".join(parts)


def junit(report: Report) -> bytes:
    cases = testcases(report)
    root = ET.Element(
        "testsuites",
        name="wallspec",
        tests=str(len(cases)),
        failures=str(sum(c["failure"] is not None for c in cases)),
        skipped=str(sum(bool(c.get("skipped")) for c in cases)),
    )
    for suite_name in dict.fromkeys(c["suite"] for c in cases):
        members = [c for c in cases if c["suite"] == suite_name]
        suite = ET.SubElement(
            root,
            "testsuite",
            name=suite_name,
            tests=str(len(members)),
            failures=str(sum(c["failure"] is not None for c in members)),
        )
        for c in members:
            case = ET.SubElement(
                suite,
                "testcase",
                classname=f"wallspec.{suite_name}",
                name=c["name"],
                time=f"{float(c['seconds'] or 0):.3f}",
            )
            if c.get("skipped"):
                ET.SubElement(case, "skipped", message=c["skipped"])
            if c["failure"] is not None:
                failure = ET.SubElement(
                    case, "failure", message=c["failure"].splitlines()[0][:200] if c["failure"] else "failed"
                )
                failure.text = c["failure"]
    ET.indent(root)
    text: bytes = ET.tostring(root, encoding="utf-8", xml_declaration=True)
    return text + b"\n"


def write(report: Report, out: Path) -> list[Path]:
    """All four files, written together (all or nothing)."""
    context = {"r": report, "summary": summary(report)}
    files = {
        "report.md": _ENV.get_template("report.md.j2").render(context).encode(),
        "report.html": _HTML.get_template("report.html.j2").render(context).encode(),
        "junit.xml": junit(report),
        "report.json": (json.dumps(report.as_json(), indent=2, allow_nan=False, default=str) + "\n").encode(),
        **({"report.lcov": report.lcov.encode()} if report.lcov else {}),
    }
    write_tree(out, files)
    return [out / name for name in files]

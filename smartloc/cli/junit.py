"""JUnit XML for ``smartloc verify --junit``: one test suite per net, one test case per property.

The layout is the de-facto schema CI systems render (Jenkins, GitLab, GitHub Actions test
reporters, Azure): ``testsuites > testsuite > testcase`` with ``failure`` for a property whose
verdict is not the expected one (the message says which; the body is the counterexample) and
``error`` for an inconclusive verdict or a net that could not be read.
"""

from __future__ import annotations

import datetime as dt
import os
import re
import socket
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from smartloc.errors import InputFileError, UserError
from smartloc.net.verify import NetReport, PropertyResult

__all__ = ["NetOutcome", "junit_xml", "property_explanation", "write_junit"]

# XML 1.0 cannot hold most control characters, even escaped.
_BAD_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff]")


@dataclass(frozen=True)
class NetOutcome:
    """What happened to one net given to ``smartloc verify``.

    Attributes:
        file: The net file as the user named it.
        report: The verification report, when the net could be read and checked.
        error: The input error otherwise.
        require_properties: ``verify --require-properties``: a report without properties is
            a failure (test case ``properties declared``, type ``NoProperties``).
        hint: For a report without properties, how to give the net some (a PNML file
            cannot hold a ``properties:`` block); empty: add a block or give -p FORMULA.
    """

    file: str
    report: NetReport | None = None
    error: UserError | None = None
    require_properties: bool = False
    hint: str = ""


def _clean(text: str) -> str:
    return _BAD_XML.sub("?", text)


def property_explanation(result: PropertyResult) -> str:
    """The plain-text verdict, trace and notes of one property (the failure body)."""
    verdict = "holds" if result.holds else "fails"
    want = "hold" if result.expected else "fail"
    lines = [f"{result.formula}  [{result.graph} graph]: {verdict}, expected to {want}"]
    if result.description:
        lines.append(result.description)
    if result.trace:
        kind = "witness" if result.holds else "counterexample"
        lines.append(f"{kind}:")
        for i, step in enumerate(result.trace):
            loop = (
                f"  (loops back to step {result.loop_start})"
                if (result.loop_start is not None and i == len(result.trace) - 1)
                else ""
            )
            lines.append(f"  {i}. {step.describe()}{loop}")
    lines.extend(f"note: {n}" for n in result.notes)
    return "\n".join(lines)


def _error_text(exc: UserError) -> tuple[str, str]:
    if isinstance(exc, InputFileError):
        return exc.summary, "\n".join(d.format() for d in exc.diagnostics)
    return str(exc).partition("\n")[0], str(exc)


def junit_xml(outcomes: Sequence[NetOutcome], *, timestamp: dt.datetime | None = None) -> str:
    """The JUnit XML document for a verification run.

    Args:
        outcomes: One entry per net, in command-line order.
        timestamp: When the run started (default: now, UTC).

    Returns:
        The XML text, UTF-8 declaration included.
    """
    stamp = (timestamp or dt.datetime.now(dt.UTC)).replace(microsecond=0).isoformat()
    host = socket.gethostname()
    root = ET.Element("testsuites", name="smartloc verify")
    totals = {"tests": 0, "failures": 0, "errors": 0}
    total_time = 0.0
    for out in outcomes:
        suite = ET.SubElement(root, "testsuite", name=_clean(out.file), timestamp=stamp)
        suite.set("hostname", host)
        counts = {"tests": 0, "failures": 0, "errors": 0}
        seconds = 0.0
        if out.report is None:
            counts["tests"] = counts["errors"] = 1
            case = ET.SubElement(
                suite, "testcase", name="read and check the net", classname=_clean(out.file)
            )
            case.set("time", "0")
            assert out.error is not None
            message, body = _error_text(out.error)
            err = ET.SubElement(case, "error", message=_clean(message), type="InputError")
            err.text = _clean(body)
        else:
            report = out.report
            seconds = report.seconds
            props = ET.SubElement(suite, "properties")
            for gname, g in report.graphs.items():
                ET.SubElement(props, "property", name=f"{gname}.states", value=str(g.states))
                ET.SubElement(props, "property", name=f"{gname}.edges", value=str(g.edges))
            if not report.properties and out.require_properties:
                counts["tests"] = counts["failures"] = 1
                case = ET.SubElement(
                    suite, "testcase", name="properties declared", classname=_clean(out.file)
                )
                case.set("time", "0")
                fail = ET.SubElement(
                    case,
                    "failure",
                    message="no properties, nothing was checked (--require-properties)",
                    type="NoProperties",
                )
                fail.text = (
                    out.hint
                    or "add a `properties:` block (docs/verification.md) or give -p FORMULA"
                )
            for result in report.properties:
                counts["tests"] += 1
                case = ET.SubElement(
                    suite,
                    "testcase",
                    name=_clean(result.name),
                    classname=_clean(f"{report.net or Path(out.file).stem}.{result.graph}"),
                    file=_clean(out.file),
                    time=f"{result.seconds:.6f}",
                )
                body = _clean(property_explanation(result))
                if not result.conclusive:
                    counts["errors"] += 1
                    err = ET.SubElement(
                        case,
                        "error",
                        message=_clean(f"{result.formula}: inconclusive"),
                        type="Inconclusive",
                    )
                    err.text = body
                elif not result.passed:
                    counts["failures"] += 1
                    verdict = "holds" if result.holds else "fails"
                    want = "hold" if result.expected else "fail"
                    fail = ET.SubElement(
                        case,
                        "failure",
                        message=_clean(f"{result.formula}: {verdict}, expected to {want}"),
                        type="PropertyViolation",
                    )
                    fail.text = body
                else:
                    out_el = ET.SubElement(case, "system-out")
                    out_el.text = body
        for k, v in counts.items():
            suite.set(k, str(v))
            totals[k] += v
        suite.set("skipped", "0")
        suite.set("time", f"{seconds:.6f}")
        total_time += seconds
    for k, v in totals.items():
        root.set(k, str(v))
    root.set("time", f"{total_time:.6f}")
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_junit(outcomes: Sequence[NetOutcome], path: str | Path) -> Path:
    """Write the JUnit XML atomically (a partial file never replaces a good one).

    Args:
        outcomes: One entry per net.
        path: The output file; its folder is created when missing.

    Returns:
        The path written.

    Raises:
        UserError: The file cannot be written (the message says why).
    """
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(junit_xml(outcomes))
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError as exc:
        raise UserError(f"--junit {path}: cannot write the report: {exc.strerror or exc}") from exc
    return target

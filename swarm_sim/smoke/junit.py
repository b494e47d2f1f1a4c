"""JUnit XML of smoke results, the report CI systems read (GitHub, GitLab, Jenkins): one
``<testsuite name="swarm-sim smoke">`` with a ``<testcase>`` per item (``classname`` its kind,
``name`` the item), a ``<failure>`` with the message for each that failed."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from swarm_sim.smoke.run import Result


def write(results: list[Result], path: str | Path, interrupted: bool = False) -> Path:
    """Write the report to ``path`` (its folder is made); an interrupted run's report holds the
    items that ended and says so in a ``<system-err>``."""
    failures = sum(not r.passed for r in results)
    total = sum(r.seconds for r in results if math.isfinite(r.seconds))
    suite = ET.Element("testsuite", name="swarm-sim smoke", tests=str(len(results)),
                       failures=str(failures), errors="0", skipped="0", time=f"{total:.3f}")
    for r in results:
        case = ET.SubElement(suite, "testcase", classname=f"swarm-sim.smoke.{r.item.kind}",
                             name=r.item.name, time=f"{r.seconds:.3f}" if math.isfinite(r.seconds) else "0")
        if r.passed:
            ET.SubElement(case, "system-out").text = r.message
        else:
            ET.SubElement(case, "failure", message=r.message, type="SmokeCheckFailed").text = r.message
    if interrupted:
        ET.SubElement(suite, "system-err").text = "interrupted: the items not listed were not checked"
    root = ET.Element("testsuites", name="swarm-sim smoke", tests=str(len(results)),
                      failures=str(failures), time=f"{total:.3f}")
    root.append(suite)
    ET.indent(root)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
    return path

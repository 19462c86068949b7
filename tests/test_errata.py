"""Errata ids agree between docs/ERRATA.md, auv_mujoco/errata.py and the code that cites them."""

from __future__ import annotations

import re
from pathlib import Path

from auv_mujoco.errata import ERRATA

ROOT = Path(__file__).resolve().parent.parent
ID = re.compile(r"\bE-[A-Z0-9][A-Z0-9-]*[A-Z0-9]\b")


def test_every_erratum_has_a_section_and_every_section_an_id() -> None:
    doc = (ROOT / "docs" / "ERRATA.md").read_text()
    headings = re.findall(r"^## (E-[A-Z0-9-]+)$", doc, flags=re.MULTILINE)
    assert headings == list(ERRATA)


def test_ids_cited_in_code_exist() -> None:
    cited: set[str] = set()
    for folder in ("auv_mujoco", "controllers"):
        for path in (ROOT / folder).rglob("*.py"):
            cited |= set(ID.findall(path.read_text()))
    assert cited, "the code cites no errata"
    assert cited <= set(ERRATA), sorted(cited - set(ERRATA))

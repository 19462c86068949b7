"""The README opens with the two set-up commands, CI runs the second, and its links resolve."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def test_readme_starts_with_install_and_test_commands_and_ci_runs_the_test_command() -> None:
    blocks = re.findall(r"```bash\n(.*?)\n```", README, flags=re.S)
    assert len(blocks) >= 2
    main, tests = blocks[0].strip(), blocks[1].strip()
    assert "pip install -e ." in main and main.endswith("auv-testbed reproduce")
    assert "'.[test]'" in tests and tests.endswith("pytest")
    assert README.index(blocks[1]) < README.index("## ")  # both come before the first section
    ci = (ROOT / ".ci" / "run").read_text()
    assert tests in ci


def test_readme_links_and_figures_exist() -> None:
    targets = re.findall(r"\]\(([^)#]+)\)", README)
    local = [t for t in targets if "://" not in t]
    assert any(t.endswith(".png") for t in local)
    missing = [t for t in local if not (ROOT / t).exists()]
    assert not missing, missing

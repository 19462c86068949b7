"""The reproduction report, rebuilt from saved files (5-s runs of paper-s1 and paper-s2)."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest

from auv_mujoco import report as Rp
from auv_mujoco.errata import ERRATA
from auv_mujoco.errors import ConfigError
from auv_mujoco.trajectory import Trajectory
from tests.conftest import make_mini_reproduce

SHORT_S = 5.0


@pytest.fixture(scope="module")
def repro(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("repro")
    summary = make_mini_reproduce(out, ("paper-s1", "paper-s2"))
    return out, summary


@pytest.fixture(scope="module")
def built(repro) -> tuple[Path, str, str]:
    out, _ = repro
    md_path = Rp.write_report(out)
    return out, md_path.read_text(), (out / "report.html").read_text()


def test_report_files_written(built) -> None:
    out, md, page = built
    assert (out / "report.md").is_file() and (out / "report.html").is_file()
    assert page.startswith("<!DOCTYPE html>")
    assert "report_files/" in md
    # no temporary files left behind
    assert not [p for p in out.iterdir() if ".tmp-" in p.name]


def test_html_is_self_contained(built) -> None:
    out, md, page = built
    images = re.findall(r'<img [^>]*src="([^"]+)"', page)
    assert images, "no figures embedded"
    for src in images:
        assert src.startswith("data:image/png;base64,")
        data = base64.b64decode(src.split(",", 1)[1])
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert not re.search(r'(src|href)="(?!data:)', page)
    assert len(images) == len(re.findall(r"!\[", md))


def test_claims_table_has_each_label_and_value(built, repro) -> None:
    _, md, _ = built
    _, summary = repro
    for label in summary["configurations"]:
        assert label in md
    for row in summary["claims"]:
        assert row["text"] in md
        for r in row["results"].values():
            if r["measured"] is not None:
                assert f"{r['measured']:.3g} {row['unit']}: " in md
    held, total = Rp.count_holds(summary)
    assert f"{held} of {total} claim checks hold" in md


def test_failing_depth_claim_explained_by_heave_invariant(built, repro) -> None:
    out, md, _ = built
    _, summary = repro
    z_claim = next(r for r in summary["claims"] if r["id"] == "s1-z-settling")
    assert any(r["verdict"] == "fails" for r in z_claim["results"].values())
    section = md.split("### s1-z-settling", 1)[1].split("\n### ", 1)[0]
    assert "**Heave invariant.**" in section and "Phi0 / Z_w" in section
    assert "heave_paper-s1.png" in section
    # the numbers in the table are those of the saved trajectory
    run_id = z_claim["results"]["analytic:paper-corrected/paper-text"]["run"].split("/", 1)[1]
    tr = Trajectory.load_npz(out / "runs" / run_id / "trajectory.npz")
    assert f"| {tr.eta[-1, 2]:.3g} |" in section


def test_tradeoff_and_reaching_and_observer_diagnostics(built) -> None:
    _, md, _ = built
    assert "**Error trade-off on S = 0.**" in md
    s2 = md.split("### s2-xyz-settling", 1)[1].split("\n### ", 1)[0]
    assert "**Reaching condition.**" in s2 and "reaching_paper-s2.png" in s2
    w = md.split("### s1-weights-to-zero", 1)[1].split("\n### ", 1)[0]
    assert "**Observer stability.**" in w and "-5, -2" in w


def test_printed_observer_section(built) -> None:
    _, md, _ = built
    section = md.split("## The printed observer", 1)[1].split("\n## ", 1)[0]
    assert "2, 5" in section and "**no**" in section
    assert "printed_observer.png" in section


def test_errata_and_commands(built, repro) -> None:
    out, md, _ = built
    config = json.loads(next((out / "runs").glob("*/config.json")).read_text())
    for eid in config["errata_in_force"]:
        assert f"`{eid}`" in md and ERRATA[eid].replace("|", "\\|") in md  # md table escape
    assert "docs/ERRATA.md" in md
    assert f"auv-testbed reproduce --out {out}" in md
    assert f"auv-testbed report {out}" in md
    assert ("auv-testbed run --scenario paper-s1 --params paper-corrected --gains paper-text "
            "--observer paper-corrected --controller adaptive-hsmc --plant analytic") in md
    # the 5-s scenario is not the preset: the report says so
    assert "scenario differs from preset paper-s1" in md


def test_audit_shown_when_present(repro, tmp_path: Path) -> None:
    out, summary = repro
    run_id = next(iter(summary["runs"]))
    audit = {run_id: {"passed": False, "checks": [
        {"name": "heave_reachable", "passed": False, "numbers": {"z_rest": 0.0},
         "detail": "z_d = -5 m cannot be held at rest"},
        {"name": "observer_ac_hurwitz", "passed": True, "numbers": {}, "detail": "Hurwitz"}]}}
    (out / "audit.json").write_text(json.dumps(audit))
    try:
        md = Rp.write_report(out).read_text()
    finally:
        (out / "audit.json").unlink()
    section = md.split("## Audit summary", 1)[1].split("\n## ", 1)[0]
    assert "`heave_reachable`" in section and "cannot be held at rest" in section
    assert "`observer_ac_hurwitz` | passes everywhere" in section


def test_report_is_rebuilt_without_simulating(repro, monkeypatch: pytest.MonkeyPatch) -> None:
    out, _ = repro
    import auv_mujoco.runner as runner

    def boom(*args: object, **kwargs: object) -> None:
        raise AssertionError("write_report must not simulate")

    monkeypatch.setattr(runner, "run", boom)
    monkeypatch.setattr(runner, "run_stepwise", boom)
    assert Rp.write_report(out).is_file()


def test_not_a_reproduction(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="claims.json"):
        Rp.write_report(tmp_path)


def test_diagnostics_for_claim_ids() -> None:
    assert Rp.diagnostics_for("s1-z-settling", False) == ["heave"]
    assert Rp.diagnostics_for("s1-x-settling", False) == ["tradeoff"]
    assert Rp.diagnostics_for("s2-xyz-settling", True) == ["heave", "tradeoff", "reaching"]
    assert Rp.diagnostics_for("s2-weights-to-zero", True) == ["observer"]


def test_run_command_from_sources() -> None:
    config = {"sources": {"scenario": "file:my scen.toml", "vehicle": "preset:paper-printed",
                          "gains": "file:g.toml", "observer": "preset:paper-printed"},
              "controller": "ideal-hsmc", "plant": "analytic",
              "vehicle": {}, "observer": {}}
    cmd, caveats = Rp.run_command(config, "out/x")
    assert cmd == ("auv-testbed run --scenario 'my scen.toml' --params paper-printed "
                   "--gains g.toml --observer paper-printed --controller ideal-hsmc "
                   "--plant analytic --out out/x")
    assert caveats == ["vehicle differs from preset paper-printed (see config.json)",
                       "observer differs from preset paper-printed (see config.json)"]


def test_observer_rows_numbers(repro) -> None:
    out, _ = repro
    saved = Rp.load_saved(out)
    printed = saved.run_ids(group="printed-observer")
    rows = Rp.observer_rows(saved, printed)
    assert all(r[1] == "2, 5" and r[2] == "**no**" for r in rows)
    main = saved.run_ids(group="main")[:1]
    row = Rp.observer_rows(saved, main)[0]
    assert row[1] == "-5, -2" and row[2] == "yes"
    alpha = np.linalg.norm(np.linalg.inv(-np.array([[4.0, 2.0], [1.0, 3.0]])), 2)
    assert f"{2.0 * alpha**2 / 4.0:.3g}" in row[3]

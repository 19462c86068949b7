"""``auv-testbed reproduce``: the paper's three experiments on every preset, claim by claim.

The matrix: scenarios S1-S3 x vehicle {paper-printed, paper-corrected} x gains {paper-text,
paper-table}, adaptive HSMC with the corrected observer (E-AC), on each requested plant; plus
each scenario with the printed observer on both vehicle presets (text gains), whose
divergence is detected, stopped and reported. Runs go in parallel over a process pool; the
output directory is written under a temporary name and renamed when complete.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm import tqdm

from auv_mujoco import claims as C
from auv_mujoco import params as P
from auv_mujoco.atomic import commit_output_dir, discard_output_dir, prepare_output_dir, write_json
from auv_mujoco.audit import run_audit
from auv_mujoco.errata import ERRATA
from auv_mujoco.errors import UnrepresentableParams
from auv_mujoco.experiment import execute, resolved_config, write_run
from auv_mujoco.provenance import git_revision, package_versions
from auv_mujoco.runner import RunSpec
from auv_mujoco.scenarios import PAPER_SCENARIOS

VEHICLES = ("paper-printed", "paper-corrected")
GAINS = ("paper-text", "paper-table")
MARKER = "claims.json"


@dataclass(frozen=True)
class Job:
    """One run of the reproduction matrix."""

    run_id: str
    spec: RunSpec
    group: str  # "main" or "printed-observer"
    label: str  # column label in the claims table, e.g. "analytic:paper-corrected/paper-text"


def make_spec(scenario: str, vehicle: str, gains: str, observer: str, plant: str,
              controller: str = "adaptive-hsmc") -> RunSpec:
    """A run of the presets named, with its sources recorded."""
    return RunSpec(
        scenario=PAPER_SCENARIOS[scenario],
        vehicle=P.VEHICLE_PRESETS[vehicle],
        gains=P.GAIN_PRESETS[gains],
        observer=P.OBSERVER_PRESETS[observer],
        controller=controller,
        plant=plant,
        sources={"scenario": f"preset:{scenario}", "vehicle": f"preset:{vehicle}",
                 "gains": f"preset:{gains}", "observer": f"preset:{observer}"},
    )


PLANTS = ("analytic", "mujoco-4dof", "mujoco-6dof")


def jobs(plants: Sequence[str] = PLANTS) -> list[Job]:
    """The reproduction matrix, in a fixed order."""
    out: list[Job] = []
    for plant in plants:
        for scenario in PAPER_SCENARIOS:
            for vehicle in VEHICLES:
                for gains in GAINS:
                    spec = make_spec(scenario, vehicle, gains, P.DEFAULT_OBSERVER, plant)
                    out.append(Job(f"{scenario}__{plant}__{vehicle}__{gains}", spec, "main",
                                   f"{plant}:{vehicle}/{gains}"))
            for vehicle in VEHICLES:
                spec = make_spec(scenario, vehicle, "paper-text", "paper-printed", plant)
                out.append(Job(f"{scenario}__{plant}__{vehicle}__paper-text__printed-observer", spec,
                               "printed-observer", f"{plant}:{vehicle}/paper-text"))
    return out


def _execute_job(job: Job, run_root: Path, artifacts: bool) -> tuple[dict[str, Any], float, dict[str, Any]]:
    directory = run_root / job.run_id
    directory.mkdir(parents=True)
    s = job.spec
    report = run_audit(s.vehicle, s.gains, s.observer, s.scenario).to_dict()
    try:
        result = execute(s)
    except UnrepresentableParams as exc:
        metrics = unrepresentable_metrics(str(exc))
        write_json(directory / "metrics.json", metrics)
        write_json(directory / "config.json", resolved_config(s))
        return metrics, 0.0, report
    write_run(directory, result, recording=directory / "recording.rrd" if artifacts else None,
              figures=artifacts)
    return result.metrics, result.wall_s, report


def unrepresentable_metrics(reason: str) -> dict[str, Any]:
    """The metrics record of a run its plant cannot represent: nothing simulated, the reason kept."""
    return {"status": "unrepresentable", "cause": reason, "t_end": 0.0, "dof": None}


def run_reproduce(out: Path, *, plants: Sequence[str] = PLANTS, workers: int | None = None,
                  progress: bool = True, artifacts: bool = True,
                  only: Sequence[Job] | None = None) -> dict[str, Any]:
    """Run the matrix into ``out`` and return the claims summary (also in ``out/claims.json``).

    With ``artifacts`` each run also gets its Rerun recording and figures, and the directory
    gets the overlay figures and ``report.md`` / ``report.html``. ``only`` replaces the
    matrix by the given jobs (e.g. shortened ones, for tests).
    """
    tmp = prepare_output_dir(out, marker=MARKER)
    try:
        all_jobs = list(only) if only is not None else jobs(plants)
        metrics: dict[str, dict[str, Any]] = {}
        wall: dict[str, float] = {}
        audits: dict[str, dict[str, Any]] = {}
        n_workers = workers or os.cpu_count() or 1
        with ProcessPoolExecutor(max_workers=n_workers) as pool:
            futures = {pool.submit(_execute_job, job, tmp / "runs", artifacts): job for job in all_jobs}
            bar = tqdm(total=len(futures), desc="reproduce", unit="run", disable=not progress or None)
            for future in as_completed(futures):
                run_id = futures[future].run_id
                metrics[run_id], wall[run_id], audits[run_id] = future.result()
                bar.update()
            bar.close()
        summary = summarise(all_jobs, metrics, wall)
        summary["audit"] = {job.run_id: audits[job.run_id] for job in all_jobs}
        write_json(tmp / "audit.json", summary["audit"])
        write_json(tmp / "claims.json", summary)
        (tmp / "claims.md").write_text(claims_markdown(summary))
        if artifacts:
            from auv_mujoco.figures import reproduce_figures
            from auv_mujoco.report import write_report

            reproduce_figures(tmp / "figures", summary, tmp / "runs")
            write_report(tmp, shown_as=out)
        commit_output_dir(tmp, out)
    except BaseException:
        discard_output_dir(tmp)
        raise
    return summary


def summarise(all_jobs: Sequence[Job], metrics: dict[str, dict[str, Any]],
              wall: dict[str, float]) -> dict[str, Any]:
    """Claim-by-claim verdicts per configuration, and the printed-observer outcomes."""
    main = [j for j in all_jobs if j.group == "main"]
    labels = list(dict.fromkeys(j.label for j in main))
    rows = []
    for claim in C.CLAIMS:
        results = {}
        for job in main:
            if job.spec.scenario.name == claim.scenario:
                verdict = C.judge(claim, metrics[job.run_id])
                results[job.label] = {**verdict, "run": f"runs/{job.run_id}"}
        rows.append({"id": claim.id, "scenario": claim.scenario, "text": claim.text,
                     "claimed": claim.claimed, "unit": claim.unit, "results": results})
    printed = [
        {"scenario": j.spec.scenario.name, "configuration": j.label,
         "status": metrics[j.run_id]["status"], "cause": metrics[j.run_id]["cause"],
         "t_end": metrics[j.run_id]["t_end"], "run": f"runs/{j.run_id}"}
        for j in all_jobs if j.group == "printed-observer"
    ]
    runs = {j.run_id: {"label": j.label, "scenario": j.spec.scenario.name, "group": j.group,
                       "metrics": metrics[j.run_id], "wall_s": wall[j.run_id]} for j in all_jobs}
    return {
        "configurations": labels,
        "claims": rows,
        "printed_observer": printed,
        "runs": runs,
        "rules": {"approx_factor": C.APPROX_FACTOR, "no_overshoot_pct": C.NO_OVERSHOOT_PCT,
                  "zero_fraction": C.ZERO_FRACTION, "track_fraction": C.TRACK_FRACTION,
                  "negligible_rad": C.NEGLIGIBLE_RAD},
        "versions": package_versions(),
        "git_revision": git_revision(),
    }


def _fmt(value: float | None) -> str:
    if value is None:
        return "-"
    return f"{value:.3g}"


def _measured(value: float | None, unit: str) -> str:
    if value is None:
        return "never settles" if unit == "s" else "undefined"
    return f"{_fmt(value)} {unit}"


_MARK = {C.HOLDS: "holds", C.FAILS: "**fails**", C.NOT_MEASURED: "not measured"}


def claims_markdown(summary: dict[str, Any]) -> str:
    """The claims table as markdown: one table per scenario, one column per configuration."""
    unrepresentable = [label for label in summary["configurations"]
                       if all(str(r.get("note") or "").startswith("unrepresentable")
                              for row in summary["claims"] for lab, r in row["results"].items()
                              if lab == label)]
    labels = [label for label in summary["configurations"] if label not in unrepresentable]
    lines = ["# Claims of Vu et al. 2021, Sec. 4, against measurement", "",
             "Each cell: measured value, verdict. Rules: docs/metrics.md. "
             "Rerun: `auv-testbed reproduce`.", ""]
    if unrepresentable:
        lines += ["Not simulated, because the plant cannot represent the vehicle (reasons in the "
                  "printed-observer table below): " + ", ".join(unrepresentable) + ".", ""]
    for scenario in PAPER_SCENARIOS:
        lines += [f"## {scenario}", "",
                  "| claim | paper | " + " | ".join(labels) + " |",
                  "|---|---|" + "---|" * len(labels)]
        for row in summary["claims"]:
            if row["scenario"] != scenario:
                continue
            cells = []
            for label in labels:
                r = row["results"].get(label)
                if r is None:
                    cells.append("")
                elif r["verdict"] == C.NOT_MEASURED:
                    cells.append(f"not measured ({str(r['note']).split(':', 1)[0]})")
                else:
                    cells.append(f"{_measured(r['measured'], row['unit'])}: {_MARK[r['verdict']]}")
            lines.append(f"| {row['text']} | {row['claimed']} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += ["## The printed observer (A_c = [[4, 2], [1, 3]], E-AC)", "",
              "| scenario | configuration | status | cause |", "|---|---|---|---|"]
    for p in summary["printed_observer"]:
        lines.append(f"| {p['scenario']} | {p['configuration']} | {p['status']} | {p['cause'] or ''} |")
    lines += ["", "## Model audit (`auv-testbed audit`)", "",
              "Failing checks per run configuration (every check and its numbers: audit.json).", "",
              "| run | failing checks |", "|---|---|"]
    for run_id, report in summary.get("audit", {}).items():
        failing = [c["name"] for c in report["checks"] if not c["passed"]]
        lines.append(f"| {run_id} | {', '.join(failing) or 'none'} |")
    held = sum(r["verdict"] == C.HOLDS for row in summary["claims"] for r in row["results"].values())
    total = sum(len(row["results"]) for row in summary["claims"])
    lines += ["", f"{held} of {total} claim checks hold.", "",
              "Errata ids used here are explained in docs/ERRATA.md "
              f"({len(ERRATA)} entries).", ""]
    return "\n".join(lines)

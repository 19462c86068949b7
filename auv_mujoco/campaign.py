"""Running a campaign: a process pool or Dask, an append-only run log, resume, summary, figures.

Output directory:

================  ======================================================================
file              content
================  ======================================================================
campaign.json     the campaign's fingerprint and resolved settings (written first)
runs.jsonl        one JSON line per finished run, appended and flushed as it finishes:
                  key, indices, inputs, seed, status, criteria values, metrics
runs.csv          the same as a flat table (rewritten atomically at the end)
summary.json/.md  success rate per criterion, controller and plant; error distributions;
                  the most influential input per controller (|Spearman rho|)
figures/*.png     histograms of the criteria, metric against the most influential input
================  ======================================================================

An interrupted campaign (Ctrl-C, a killed process) keeps every finished run; rerunning the same
command resumes it, skipping the keys already in ``runs.jsonl`` (a torn last line is dropped).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Callable, Generator, Iterable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from auv_mujoco.atomic import atomic_path, write_json
from auv_mujoco.campaign_spec import CRITERIA, CampaignSpec, Task, criterion_values
from auv_mujoco.errors import ConfigError, UnrepresentableParams
from auv_mujoco.experiment import execute

LOG = "runs.jsonl"


def run_task(spec: CampaignSpec, task: Task) -> dict[str, Any]:
    """Execute one run and return its log record (a pure function of the campaign and task)."""
    base = {"key": task.key, "index": task.index, "draw": task.draw, "grid_point": task.grid_point,
            "controller": task.controller, "plant": task.plant, "seed": task.seed,
            "inputs": task.inputs}
    try:
        result = execute(spec.run_spec(task))
    except UnrepresentableParams as exc:
        return {**base, "status": "unrepresentable", "cause": str(exc), "criteria": {}, "success": None,
                "metrics": None}
    metrics = result.metrics
    values = criterion_values(metrics) if metrics["status"] == "ok" else {}
    passed = {name: values.get(name) is not None and values[name] <= limit  # type: ignore[operator]
              for name, limit in spec.criteria.items()}
    return {**base, "status": metrics["status"], "cause": metrics["cause"], "criteria": values,
            "passed": passed, "success": all(passed.values()) if metrics["status"] == "ok" else False,
            "metrics": metrics}


def read_log(path: Path) -> list[dict[str, Any]]:
    """Records of a run log; a torn last line (killed mid-write) is dropped and truncated away."""
    if not path.exists():
        return []
    records: list[dict[str, Any]] = []
    good = 0
    with path.open("rb") as fh:
        data = fh.read()
    for line in data.splitlines(keepends=True):
        if not line.endswith(b"\n"):
            break
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError:
            break
        good += len(line)
    if good != len(data):
        with path.open("r+b") as fh:
            fh.truncate(good)
    return records


def _prepare(spec: CampaignSpec, out: Path) -> list[dict[str, Any]]:
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"cannot write output directory {out}: {exc.strerror or exc}") from None
    meta_path = out / "campaign.json"
    meta = {"fingerprint": spec.fingerprint, "name": spec.name, "source": spec.source,
            "campaign": spec.raw}
    if meta_path.exists():
        old = json.loads(meta_path.read_text())
        if old.get("fingerprint") != spec.fingerprint:
            raise ConfigError(f"{out} holds a different campaign ({old.get('name')}); "
                              "use a new --out or remove it")
    elif any(out.iterdir()):
        raise ConfigError(f"output directory {out} is not empty and holds no campaign; use a new --out")
    else:
        write_json(meta_path, meta)
    return read_log(out / LOG)


Executor = Callable[[CampaignSpec, list[Task], int], Generator[dict[str, Any], None, None]]


def _serial(spec: CampaignSpec, tasks: list[Task], workers: int) -> Generator[dict[str, Any], None, None]:
    for task in tasks:
        yield run_task(spec, task)


def _pool(spec: CampaignSpec, tasks: list[Task], workers: int) -> Generator[dict[str, Any], None, None]:
    pool = ProcessPoolExecutor(max_workers=workers)
    try:
        pending = {pool.submit(run_task, spec, t) for t in tasks}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                yield future.result()
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


Records = Generator[dict[str, Any], None, None]


def _dask(address: str) -> Executor:
    def execute_on_dask(spec: CampaignSpec, tasks: list[Task], workers: int) -> Records:
        try:
            from dask.distributed import Client, LocalCluster, as_completed
        except ImportError:
            raise ConfigError("--scheduler needs dask[distributed]: pip install -e '.[dask]'") from None
        cluster = None
        if address == "local":
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=":0")
            client = Client(cluster)
        else:
            try:
                client = Client(address, timeout=10)
            except OSError as exc:
                raise ConfigError(f"cannot reach Dask scheduler {address}: {exc}") from None
        try:
            futures = [client.submit(run_task, spec, t, key=f"run-{spec.fingerprint}-{t.key}", pure=False)
                       for t in tasks]
            for future in as_completed(futures):
                yield future.result()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return execute_on_dask


def run_campaign(spec: CampaignSpec, out: Path, *, workers: int | None = None,
                 scheduler: str | None = None, progress: bool = True,
                 limit: int | None = None) -> dict[str, Any]:
    """Run (or resume) ``spec`` into ``out``; returns the summary. ``limit`` caps new runs."""
    done = _prepare(spec, out)
    done_keys = {r["key"] for r in done}
    tasks = [t for t in spec.tasks() if t.key not in done_keys]
    if limit is not None:
        tasks = tasks[:limit]
    n_workers = workers or os.cpu_count() or 1
    if scheduler:
        executor: Executor = _dask(scheduler)
    elif n_workers == 1:
        executor = _serial
    else:
        executor = _pool
    bar = tqdm(total=len(tasks), desc=spec.name, unit="run", disable=not progress or None)
    records = executor(spec, tasks, n_workers)
    finished = 0
    try:
        with (out / LOG).open("a") as log:
            for record in records:
                log.write(json.dumps(record, allow_nan=False) + "\n")
                log.flush()
                os.fsync(log.fileno())
                finished += 1
                bar.update()
    except KeyboardInterrupt:
        records.close()  # cancels what has not started
        raise CampaignInterrupted(len(done) + finished, len(spec.tasks())) from None
    finally:
        bar.close()
    return write_summary(spec, out)


class CampaignInterrupted(Exception):
    """Ctrl-C during a campaign: the finished runs are kept in the log."""

    def __init__(self, kept: int, total: int) -> None:
        super().__init__(f"interrupted: {kept} of {total} runs kept; rerun the same command to resume")
        self.kept, self.total = kept, total


def _finite(values: Iterable[float | None]) -> np.ndarray:
    return np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)


def _spearman(x: np.ndarray, y: np.ndarray) -> float | None:
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return None
    rx, ry = np.argsort(np.argsort(x)), np.argsort(np.argsort(y))
    return float(np.corrcoef(rx, ry)[0, 1])


def summarise(spec: CampaignSpec, records: list[dict[str, Any]]) -> dict[str, Any]:
    """Success rates, distributions and sensitivities per controller and plant."""
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in sorted(records, key=lambda r: r["index"]):
        groups.setdefault(f"{r['controller']} on {r['plant']}", []).append(r)
    out: dict[str, Any] = {}
    for label, rs in groups.items():
        ok = [r for r in rs if r["status"] == "ok"]
        entry: dict[str, Any] = {
            "runs": len(rs),
            "status": {s: sum(r["status"] == s for r in rs) for s in sorted({r["status"] for r in rs})},
            "success_rate": (sum(bool(r["success"]) for r in rs) / len(rs)) if spec.criteria else None,
            "criteria": {},
        }
        for name, limit in spec.criteria.items():
            vals = _finite(r["criteria"].get(name) for r in ok)
            entry["criteria"][name] = {
                "limit": limit,
                "success_rate": sum(bool(r.get("passed", {}).get(name)) for r in rs) / len(rs),
                "median": float(np.median(vals)) if vals.size else None,
                "p05": float(np.percentile(vals, 5)) if vals.size else None,
                "p95": float(np.percentile(vals, 95)) if vals.size else None,
            }
        target = next(iter(spec.criteria), "final_xy_error_m")
        rho = {}
        for name in sorted({k for r in ok for k in r["inputs"]}):
            pairs = [(r["inputs"][name], r["criteria"].get(target)) for r in ok
                     if r["criteria"].get(target) is not None]
            if pairs:
                xs, ys = np.array(pairs, dtype=float).T
                rho[name] = _spearman(xs, ys)
        ranked = sorted((k for k in rho if rho[k] is not None), key=lambda k: -abs(rho[k] or 0.0))
        entry["sensitivity"] = {"metric": target, "spearman": rho,
                                "most_influential": ranked[0] if ranked else None}
        out[label] = entry
    return {"name": spec.name, "fingerprint": spec.fingerprint, "total_runs": len(spec.tasks()),
            "finished_runs": len(records), "criteria": spec.criteria, "groups": out}


def summary_markdown(summary: dict[str, Any]) -> str:
    """The summary as markdown tables."""
    lines = [f"# Campaign {summary['name']}", "",
             f"{summary['finished_runs']} of {summary['total_runs']} runs finished.", ""]
    crit = list(summary["criteria"])
    lines += ["| controller on plant | runs | status | success | "
              + " | ".join(f"{c} <= {summary['criteria'][c]:g}" for c in crit) + " |",
              "|---|---|---|---|" + "---|" * len(crit)]
    for label, g in summary["groups"].items():
        status = ", ".join(f"{k} {v}" for k, v in g["status"].items())
        rate = "-" if g["success_rate"] is None else f"{100 * g['success_rate']:.0f} %"
        cells = [f"{100 * g['criteria'][c]['success_rate']:.0f} % (median {_fmt(g['criteria'][c]['median'])})"
                 for c in crit]
        lines.append(f"| {label} | {g['runs']} | {status} | {rate} | " + " | ".join(cells) + " |")
    lines += ["", "Distributions (5th percentile / median / 95th percentile of finished runs):", "",
              "| controller on plant | " + " | ".join(crit) + " | most influential input (Spearman rho) |",
              "|---|" + "---|" * (len(crit) + 1)]
    for label, g in summary["groups"].items():
        cells = [f"{_fmt(g['criteria'][c]['p05'])} / {_fmt(g['criteria'][c]['median'])} / "
                 f"{_fmt(g['criteria'][c]['p95'])}" for c in crit]
        top = g["sensitivity"]["most_influential"]
        rho = g["sensitivity"]["spearman"].get(top) if top else None
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {top or '-'} ({_fmt(rho)}) |")
    lines += ["", "Criteria: " + "; ".join(f"{c}: {CRITERIA[c][0]} ({CRITERIA[c][1]})" for c in crit), ""]
    return "\n".join(lines)


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.3g}"


def write_summary(spec: CampaignSpec, out: Path) -> dict[str, Any]:
    """Write runs.csv, summary.json, summary.md and the figures from the run log."""
    records = read_log(out / LOG)
    summary = summarise(spec, records)
    write_json(out / "summary.json", summary)
    with atomic_path(out / "summary.md") as tmp:
        tmp.write_text(summary_markdown(summary))
    _write_csv(out / "runs.csv", records, spec)
    summary["figures"] = [str(p.relative_to(out)) for p in campaign_figures(out / "figures", spec, records,
                                                                            summary)]
    return summary


def _write_csv(path: Path, records: list[dict[str, Any]], spec: CampaignSpec) -> None:
    inputs = sorted({k for r in records for k in r["inputs"]})
    header = ["key", "draw", "grid_point", "controller", "plant", "seed", "status", "success",
              *inputs, *spec.criteria]
    buf = io.StringIO()
    writer = csv.writer(buf)
    writer.writerow(header)
    for r in sorted(records, key=lambda r: r["index"]):
        writer.writerow([r["key"], r["draw"], r["grid_point"], r["controller"], r["plant"], r["seed"],
                         r["status"], r["success"], *(r["inputs"].get(k) for k in inputs),
                         *(r["criteria"].get(c) for c in spec.criteria)])
    with atomic_path(path) as tmp:
        tmp.write_text(buf.getvalue())


def campaign_figures(folder: Path, spec: CampaignSpec, records: list[dict[str, Any]],
                     summary: dict[str, Any]) -> list[Path]:
    """Histograms of each criterion per controller, and the first criterion against the top input."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    ok = [r for r in records if r["status"] == "ok"]
    labels = list(summary["groups"])
    for name, limit in spec.criteria.items():
        fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
        for label in labels:
            vals = _finite(r["criteria"].get(name) for r in ok
                           if f"{r['controller']} on {r['plant']}" == label)
            if vals.size:
                ax.hist(vals, bins=20, alpha=0.5, label=f"{label} (n={vals.size})")
        ax.axvline(limit, color="k", linestyle="--", label=f"criterion {limit:g}")
        ax.set_xlabel(f"{name} ({CRITERIA[name][1]})")
        ax.set_ylabel("runs")
        ax.set_title(f"{spec.name}: {CRITERIA[name][0]}")
        ax.legend(fontsize=8)
        written.append(_save(fig, folder / f"hist_{name}.png"))
        plt.close(fig)
    target = next(iter(spec.criteria), None)
    if target:
        fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
        plotted = False
        for label in labels:
            top = summary["groups"][label]["sensitivity"]["most_influential"]
            if not top:
                continue
            pts = [(r["inputs"][top], r["criteria"].get(target)) for r in ok
                   if f"{r['controller']} on {r['plant']}" == label and r["criteria"].get(target) is not None]
            if pts:
                xs, ys = np.array(pts, dtype=float).T
                ax.scatter(xs, ys, s=12, label=f"{label}: {top}")
                plotted = True
        ax.set_xlabel("most influential input (value drawn)")
        ax.set_ylabel(f"{target} ({CRITERIA[target][1]})")
        ax.set_title(f"{spec.name}: {target} against the most influential input")
        if plotted:
            ax.legend(fontsize=8)
        written.append(_save(fig, folder / "sensitivity.png"))
        plt.close(fig)
    return written


def _save(fig: Any, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=110)
    return path

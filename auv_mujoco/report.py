"""``auv-testbed report DIR``: the reproduction report, rebuilt from what a reproduction saved.

:func:`write_report` reads ``DIR/claims.json``, ``DIR/runs/<id>/{metrics,config}.json``,
``DIR/runs/<id>/trajectory.npz`` and, when present, ``DIR/audit.json``; it simulates
nothing. It writes ``DIR/report.md`` (figures linked from ``DIR/report_files/``) and
``DIR/report.html`` (self-contained: the same figures embedded as base64 PNG), each
atomically. Sections:

1. provenance and the overall count of claim checks that hold;
2. the audit summary (``audit.json``: ``{key: {"passed", "checks": [...]}}``, keyed by run id
   or by preset label);
3. the claim-by-claim table, one column per configuration label ``plant:vehicle/gains``;
4. for every claim that fails, the diagnostic that explains it, with its numbers and figure:
   the heave invariant Phi (depth claims), the S = 0 error trade-off (x, y, psi claims), the
   reaching condition sigma against ||(lam g1 + beta g2) Delta|| (claims under a disturbance)
   and the observer's stability (weight-norm claims and the printed observer);
5. every configuration overlaid per scenario;
6. the errata in force, with their one-line summaries (``docs/ERRATA.md`` has the text);
7. the exact commands that rerun everything.
"""

from __future__ import annotations

import base64
import html
import json
import shlex
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from auv_mujoco import figures as F
from auv_mujoco.atomic import atomic_path
from auv_mujoco.errata import ERRATA
from auv_mujoco.errors import ConfigError

FIGURE_DIR = "report_files"
ERRATA_DOC = "docs/ERRATA.md"
FAILS, HOLDS, NOT_MEASURED = "fails", "holds", "not measured"


# --- a tiny document model, rendered to markdown and to HTML -----------------------------------


@dataclass(frozen=True)
class Heading:
    """A section title."""

    level: int
    text: str


@dataclass(frozen=True)
class Para:
    """A paragraph (markdown inline syntax: ``code``, **bold**)."""

    text: str


@dataclass(frozen=True)
class Table:
    """A table with a header row."""

    header: list[str]
    rows: list[list[str]]


@dataclass(frozen=True)
class Code:
    """A block of shell commands."""

    text: str


@dataclass(frozen=True)
class Image:
    """A figure: a PNG under ``DIR/report_files`` and its caption."""

    path: Path
    caption: str


Block = Heading | Para | Table | Code | Image


@dataclass
class Document:
    """The blocks of the report, in order."""

    blocks: list[Block] = field(default_factory=list)

    def add(self, *blocks: Block) -> None:
        """Append blocks."""
        self.blocks.extend(blocks)


def render_markdown(doc: Document, base: Path) -> str:
    """Markdown; images are linked relative to ``base`` (the report's directory)."""
    out: list[str] = []
    for b in doc.blocks:
        if isinstance(b, Heading):
            out += ["#" * b.level + " " + b.text, ""]
        elif isinstance(b, Para):
            out += [b.text, ""]
        elif isinstance(b, Table):
            out.append("| " + " | ".join(_md_cell(h) for h in b.header) + " |")
            out.append("|" + "---|" * len(b.header))
            out += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in b.rows]
            out.append("")
        elif isinstance(b, Code):
            out += ["```sh", b.text, "```", ""]
        else:
            out += [f"![{b.caption}]({b.path.relative_to(base).as_posix()})", "",
                    f"*{b.caption}*", ""]
    return "\n".join(out)


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


_CSS = """body{font-family:system-ui,sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;
line-height:1.45;color:#222}table{border-collapse:collapse;margin:0.8em 0;font-size:0.9em}
th,td{border:1px solid #bbb;padding:0.25em 0.5em;vertical-align:top}th{background:#eee}
td.fails{background:#fde4e4}td.holds{background:#e3f4e3}td.notmeasured{background:#eee}
pre{background:#f4f4f4;padding:0.8em;overflow-x:auto}figure{margin:1em 0}
figure img{max-width:100%;border:1px solid #ddd}figcaption{font-style:italic;font-size:0.9em}
code{background:#f4f4f4;padding:0 0.2em}"""


def render_html(doc: Document, title: str) -> str:
    """A self-contained HTML page: figures embedded as base64 PNG, no external resources."""
    body: list[str] = []
    for b in doc.blocks:
        if isinstance(b, Heading):
            anchor = _anchor(b.text)
            body.append(f'<h{b.level} id="{anchor}">{_inline(b.text)}</h{b.level}>')
        elif isinstance(b, Para):
            body.append(f"<p>{_inline(b.text)}</p>")
        elif isinstance(b, Table):
            head = "".join(f"<th>{_inline(h)}</th>" for h in b.header)
            rows = "".join("<tr>" + "".join(_html_cell(c) for c in row) + "</tr>"
                           for row in b.rows)
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif isinstance(b, Code):
            body.append(f"<pre><code>{html.escape(b.text)}</code></pre>")
        else:
            data = base64.b64encode(b.path.read_bytes()).decode("ascii")
            body.append(f'<figure><img alt="{html.escape(b.caption)}" '
                        f'src="data:image/png;base64,{data}"/>'
                        f"<figcaption>{_inline(b.caption)}</figcaption></figure>")
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"/>'
            f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>\n"
            + "\n".join(body) + "\n</body></html>\n")


def _html_cell(text: str) -> str:
    cls = ""
    if "**fails**" in text:
        cls = ' class="fails"'
    elif text.endswith(HOLDS):
        cls = ' class="holds"'
    elif text.endswith(NOT_MEASURED):
        cls = ' class="notmeasured"'
    return f"<td{cls}>{_inline(text)}</td>"


def _inline(text: str) -> str:
    """Escape, then render ``code`` and **bold** spans."""
    parts = text.split("`")
    out = []
    for i, part in enumerate(parts):
        esc = html.escape(part)
        if i % 2:
            out.append(f"<code>{esc}</code>")
        else:
            bold = esc.split("**")
            out.append("".join(f"<b>{s}</b>" if j % 2 else s for j, s in enumerate(bold)))
    return "".join(out)


def _anchor(text: str) -> str:
    return "".join(c if c.isalnum() else "-" for c in text.lower()).strip("-")


# --- what the reproduction saved -----------------------------------------------------------------


@dataclass
class Saved:
    """The saved reproduction: claims summary, per-run metrics and configs, audit."""

    out_dir: Path
    summary: dict[str, Any]
    metrics: dict[str, dict[str, Any]]
    configs: dict[str, dict[str, Any]]
    audit: dict[str, Any] | None
    _runs: dict[str, F.RunData] = field(default_factory=dict)
    #: The directory's name as the user knows it (reproduce writes under a temporary name).
    shown_as: Path | None = None

    @property
    def name(self) -> Path:
        """The output directory as shown in the report's text and commands."""
        return self.shown_as or self.out_dir

    def run(self, run_id: str) -> F.RunData:
        """The run's trajectory and config (read once)."""
        if run_id not in self._runs:
            label = self.summary["runs"][run_id]["label"]
            self._runs[run_id] = F.load_run(self.out_dir / "runs", run_id, label)
        return self._runs[run_id]

    def run_ids(self, *, scenario: str | None = None, group: str | None = None) -> list[str]:
        """Ids of the simulated runs (not the unrepresentable ones) in the summary's order."""
        return [rid for rid, r in self.summary["runs"].items()
                if (scenario is None or r["scenario"] == scenario)
                and (group is None or r["group"] == group)
                and r["metrics"]["status"] != "unrepresentable"]


def load_saved(out_dir: Path) -> Saved:
    """Read a reproduction output directory; :class:`ConfigError` if it is not one."""
    out_dir = Path(out_dir)
    claims = out_dir / "claims.json"
    if not claims.is_file():
        raise ConfigError(f"{out_dir}: no claims.json (not the output of auv-testbed reproduce)")
    summary = _read_json(claims)
    metrics, configs = {}, {}
    for run_id, info in summary["runs"].items():
        directory = out_dir / "runs" / run_id
        if not (directory / "config.json").is_file():
            raise ConfigError(f"{directory}: missing config.json")
        configs[run_id] = _read_json(directory / "config.json")
        m = directory / "metrics.json"
        metrics[run_id] = _read_json(m) if m.is_file() else info["metrics"]
    audit_path = out_dir / "audit.json"
    audit = _read_json(audit_path) if audit_path.is_file() else None
    return Saved(out_dir, summary, metrics, configs, audit)


def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read: {exc}") from None


# --- sections -----------------------------------------------------------------------------------


def _fmt(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.3g}"
    return str(value)


def _verdict_cell(result: dict[str, Any] | None, unit: str) -> str:
    if result is None:
        return ""
    verdict = result["verdict"]
    mark = "**fails**" if verdict == FAILS else verdict
    value = "-" if result["measured"] is None else f"{_fmt(result['measured'])} {unit}"
    return f"{value}: {mark}"


def count_holds(summary: dict[str, Any]) -> tuple[int, int]:
    """(claim checks that hold, all claim checks)."""
    results = [r for row in summary["claims"] for r in row["results"].values()]
    return sum(r["verdict"] == HOLDS for r in results), len(results)


def provenance_section(doc: Document, saved: Saved) -> None:
    """Title, where the data came from, and the headline count."""
    s = saved.summary
    held, total = count_holds(s)
    versions = ", ".join(f"{k} {v}" for k, v in (s.get("versions") or {}).items() if v)
    doc.add(Heading(1, "Reproduction report: Vu et al. 2021, adaptive hierarchical sliding-mode "
                       "control"),
            Para(f"Rebuilt from `{saved.name}` by `auv-testbed report` without simulating: "
                 f"{len(s['runs'])} runs, {len(s['configurations'])} configurations. "
                 f"**{held} of {total} claim checks hold.**"),
            Para(f"Git revision `{s.get('git_revision') or 'unknown'}`; {versions}."))


def audit_section(doc: Document, saved: Saved) -> None:
    """The structural audit (``audit.json``), one row per check, when the reproduction wrote one."""
    if saved.audit is None:
        return
    passed = sum(bool(r.get("passed")) for r in saved.audit.values())
    doc.add(Heading(2, "Audit summary"),
            Para(f"Generic checks of the model and controller (`auv-testbed audit`) for each of "
                 f"the {len(saved.audit)} audited configurations; {passed} pass every check. "
                 "A failed check names a property that a claim relies on."))
    fails: dict[str, dict[str, list[str]]] = {}
    example: dict[str, str] = {}
    for key, report in saved.audit.items():
        who, scenario = _audit_who(saved, key)
        for c in report.get("checks", []):
            fails.setdefault(c["name"], {})
            if not c.get("passed"):
                fails[c["name"]].setdefault(who, []).append(scenario)
                example.setdefault(c["name"], c.get("detail", ""))
    rows = []
    for name, where in fails.items():
        verdict = "passes everywhere" if not where else "**fails** for " + "; ".join(
            who + (f" ({', '.join(s for s in sc if s)})" if any(sc) else "")
            for who, sc in where.items())
        rows.append([f"`{name}`", verdict, example.get(name, "-")])
    doc.add(Table(["check", "where it fails", "detail (first failure)"], rows))


def _audit_who(saved: Saved, key: str) -> tuple[str, str]:
    """(configuration label, scenario) of an ``audit.json`` key: a run id or a label."""
    info = saved.summary["runs"].get(key)
    if info is None:
        return key, ""
    observer = " + printed observer" if info["group"] == "printed-observer" else ""
    return info["label"] + observer, info["scenario"]


def claims_section(doc: Document, saved: Saved) -> None:
    """One table per scenario: paper value against each configuration label."""
    labels = saved.summary["configurations"]
    doc.add(Heading(2, "Claims, one by one"),
            Para("Each cell: measured value and verdict under the rules of `docs/metrics.md` "
                 "(" + ", ".join(f"{k} = {v}" for k, v in saved.summary.get("rules", {}).items())
                 + "). Labels read `plant:vehicle/gains`."))
    for scenario in dict.fromkeys(row["scenario"] for row in saved.summary["claims"]):
        rows = [[row["text"], row["claimed"]]
                + [_verdict_cell(row["results"].get(lab), row["unit"]) for lab in labels]
                for row in saved.summary["claims"] if row["scenario"] == scenario]
        doc.add(Heading(3, scenario), Table(["claim", "paper", *labels], rows))


def diagnostics_for(claim_id: str, disturbed: bool) -> list[str]:
    """Which diagnostics explain a failure of ``claim_id`` (ids read ``s1-x-settling`` etc.)."""
    part = claim_id.split("-")[1] if "-" in claim_id else ""
    out = []
    if part == "weights":
        out.append("observer")
    if part in ("z", "xyz"):
        out.append("heave")
    if part in ("x", "y", "psi", "xyz"):
        out.append("tradeoff")
    if disturbed and part != "weights":
        out.append("reaching")
    return out


@dataclass
class FigureRegistry:
    """Figures of the diagnostics, drawn once per (diagnostic, scenario) and numbered."""

    fig_dir: Path
    numbers: dict[str, int] = field(default_factory=dict)

    def image(self, key: str, build: Any, caption: str) -> Image | Para:
        """The figure on first use (written as PNG); a reference to it afterwards."""
        if key in self.numbers:
            return Para(f"(See figure {self.numbers[key]} above.)")
        self.numbers[key] = len(self.numbers) + 1
        path = F.save_figure(build(), self.fig_dir, key, formats=("png",))[0]
        return Image(path, f"Figure {self.numbers[key]}. {caption}")


def failures_section(doc: Document, saved: Saved, figs: FigureRegistry) -> None:
    """For every claim that fails somewhere, the diagnostic that explains it."""
    doc.add(Heading(2, "Why claims fail: diagnostics"))
    any_fail = False
    for row in saved.summary["claims"]:
        failing = {lab: r for lab, r in row["results"].items() if r["verdict"] != HOLDS}
        if not failing:
            continue
        any_fail = True
        scenario = row["scenario"]
        run_ids = [_run_id(r["run"]) for r in failing.values()]
        disturbed = any(saved.configs[rid]["scenario"]["disturbance"]["enabled"]
                        for rid in run_ids)
        doc.add(Heading(3, f"{row['id']}: {row['text']} (paper: {row['claimed']})"),
                Para("Fails or not measured for: " + "; ".join(
                    f"{lab} ({_verdict_cell(r, row['unit'])})" for lab, r in failing.items())))
        measured = [rid for rid in run_ids if saved.metrics[rid]["status"] == "ok"]
        for rid in run_ids:
            if saved.metrics[rid]["status"] != "ok":
                doc.add(Para(f"{saved.summary['runs'][rid]['label']} {saved.metrics[rid]['status']}: "
                             f"{saved.metrics[rid]['cause']}."))
        if not measured:
            continue
        for kind in diagnostics_for(row["id"], disturbed):
            DIAGNOSTICS[kind](doc, saved, figs, scenario, measured)
    if not any_fail:
        doc.add(Para("Every claim holds on every configuration."))


def _run_id(run_ref: str) -> str:
    return run_ref.split("/", 1)[1] if run_ref.startswith("runs/") else run_ref


def _runs(saved: Saved, run_ids: Iterable[str]) -> list[F.RunData]:
    return [saved.run(rid) for rid in run_ids]


def _scenario_runs(saved: Saved, scenario: str) -> list[F.RunData]:
    """Every main run of a scenario: a diagnostic figure is drawn once and shows them all."""
    return _runs(saved, saved.run_ids(scenario=scenario, group="main"))


def heave_diagnostic(doc: Document, saved: Saved, figs: FigureRegistry, scenario: str,
                     run_ids: list[str]) -> None:
    """Phi conserved means z returns to the rest depth Phi0 / Z_w, whatever z_d is."""
    rows = []
    for r in _runs(saved, run_ids):
        tr, v = r.trajectory, r.config["vehicle"]
        phi0, drift = float(tr.phi[0]), float(np.max(np.abs(tr.phi - tr.phi[0])))
        z_rest = phi0 / v["Z_w"] if v["Z_w"] else None
        rows.append([r.label, _fmt(phi0), _fmt(drift), _fmt(z_rest), _fmt(float(tr.eta_d[-1, 2])),
                     _fmt(float(tr.eta[-1, 2]))])
    doc.add(Para("**Heave invariant.** Heave has no actuator and no restoring force (Z_0 = 0), "
                 "so Phi = Z_udot u + (m + Z_wdot) w + Z_w z + work is conserved: at rest the "
                 "vehicle returns to z = Phi0 / Z_w whatever depth is commanded."),
            Table(["configuration", "Phi0 (N s)", "max |Phi - Phi0| (N s)",
                   "rest depth Phi0/Z_w (m)", "z_d (m)", "final z (m)"], rows),
            figs.image(f"heave_{scenario}", lambda: F.heave_overlay_figure(
                _scenario_runs(saved, scenario), f"{scenario}: heave invariant and depth"),
                f"{scenario}: Phi (top) stays at Phi0; z (bottom) settles on the rest depth "
                "Phi/Z_w (dotted), not on z_d (dashed)."))


def tradeoff_diagnostic(doc: Document, saved: Saved, figs: FigureRegistry, scenario: str,
                        run_ids: list[str]) -> None:
    """On S = 0 at rest lam k1 e_x + beta k2 e_z = 0: a stuck e_z forces a steady e_x."""
    rows = []
    for r in _runs(saved, run_ids):
        err = F.tradeoff_errors(r.trajectory, r.config["gains"])
        rows.append([r.label, _fmt(F.tradeoff_ratio(r.config["gains"])),
                     _fmt(float(err["e_x"][-1])), _fmt(float(err["pred_e_x"][-1])),
                     _fmt(float(err["e_y"][-1])), _fmt(float(err["pred_e_y"][-1]))])
    doc.add(Para("**Error trade-off on S = 0.** V = S^T S / 2 decreasing drives S to 0 only. "
                 "With S = lam s1 + beta s2 at rest: lam k1 e_x + beta k2 e_z = 0 and "
                 "lam k1 e_y + beta k2 e_psi = 0, so the x (y) error settles at "
                 "-(beta k2 / (lam k1)) times the z (psi) error instead of at 0."),
            Table(["configuration", "beta k2/(lam k1)", "final e_x (m)",
                   "-(beta k2/(lam k1)) e_z (m)", "final e_y (m)",
                   "-(beta k2/(lam k1)) e_psi (m)"], rows),
            figs.image(f"tradeoff_{scenario}", lambda: F.tradeoff_overlay_figure(
                _scenario_runs(saved, scenario), f"{scenario}: error trade-off on S = 0"),
                f"{scenario}: measured e_x, e_y (solid) against what S = 0 imposes from e_z, "
                "e_psi (dashed)."))


def reaching_diagnostic(doc: Document, saved: Saved, figs: FigureRegistry, scenario: str,
                        run_ids: list[str]) -> None:
    """The reaching condition: sigma against ||(lam g1 + beta g2) Delta(t)||, as S sees Delta."""
    rows = []
    for r in _runs(saved, run_ids):
        demand = F.reaching_demand(r.trajectory, r.config)
        sigma = float(r.config["gains"]["sigma"])
        if demand is None:
            rows.append([r.label, _fmt(sigma), "undefined (singular model)", "-", "-"])
            continue
        over = float(np.mean(demand > sigma)) * 100.0
        rows.append([r.label, _fmt(sigma), _fmt(float(np.max(demand))),
                     "holds" if np.max(demand) < sigma else "**violated**", f"{over:.0f} %"])
    doc.add(Para("**Reaching condition.** With Delta added to tau, S_dot = -k S - sigma sgn(S) "
                 "+ (lam g1 + beta g2) Delta; S reaches 0 only while sigma exceeds "
                 "||(lam g1 + beta g2) Delta(t)|| (g1, g2 of eq. 14 from the run's vehicle)."),
            Table(["configuration", "sigma", "max ||(lam g1 + beta g2) Delta||", "condition",
                   "time with demand > sigma"], rows),
            figs.image(f"reaching_{scenario}", lambda: F.reaching_figure(
                _scenario_runs(saved, scenario), f"{scenario}: reaching condition under the disturbance"),
                f"{scenario}: the disturbance as S sees it (solid) against sigma (dashed), "
                "and ||S||."))


def observer_rows(saved: Saved, run_ids: Iterable[str]) -> list[list[str]]:
    """A_c eigenvalues, Hurwitz or not, the gain conditions of Sec. 3.3, and ||W-hat||."""
    rows = []
    for rid in run_ids:
        cfg, m = saved.configs[rid], saved.metrics[rid]
        obs = cfg["observer"]
        eig = F.observer_eigenvalues(cfg)
        hurwitz = bool(np.max(eig.real) < 0.0)
        a_c = np.array(obs["a_c"], dtype=float)
        try:
            alpha = float(np.linalg.norm(np.linalg.inv(a_c), 2))
            cond1 = obs["psi1"] >= obs["F1"] * alpha**2 / 4.0
            gain = f"psi1 = {obs['psi1']:.3g} {'>=' if cond1 else '<'} F1 alpha^2/4 = " \
                   f"{obs['F1'] * alpha**2 / 4.0:.3g}"
        except np.linalg.LinAlgError:
            gain = "A_c singular"
        gain += f"; psi2 = {obs['psi2']:.3g} {'>=' if obs['psi2'] >= obs['F2'] else '<'} " \
                f"F2 = {obs['F2']:.3g}"
        info = saved.summary["runs"][rid]
        rows.append([f"{info['scenario']} {info['label']}", F.format_eigenvalues(eig),
                     "yes" if hurwitz else "**no**", gain, _fmt(m.get("w_norm_max")),
                     _fmt(m.get("w_norm_final")), m["status"]])
    return rows


_OBSERVER_HEADER = ["run", "eig(A_c) (1/s)", "Hurwitz", "gain conditions (Sec. 3.3)",
                    "max ||W-hat||", "final ||W-hat||", "status"]


def observer_diagnostic(doc: Document, saved: Saved, figs: FigureRegistry, scenario: str,
                        run_ids: list[str]) -> None:
    """Observer stability for the weight-norm claims: is A_c Hurwitz, do the gains satisfy Sec. 3.3."""
    doc.add(Para("**Observer stability.** The weight laws of Sec. 3.3 bound ||W-hat|| when A_c "
                 "is Hurwitz and psi1 >= F1 alpha^2/4, psi2 >= F2 (alpha = ||A_c^-1||); nothing "
                 "in them drives the weights to zero: they settle where the estimation error "
                 "vanishes, not at 0."),
            Table(_OBSERVER_HEADER, observer_rows(saved, run_ids)),
            figs.image(f"observer_{scenario}", lambda: F.observer_figure(
                _scenario_runs(saved, scenario), f"{scenario}: NN weight norm"),
                f"{scenario}: ||W-hat||_F of every configuration."))


DIAGNOSTICS = {"heave": heave_diagnostic, "tradeoff": tradeoff_diagnostic,
               "reaching": reaching_diagnostic, "observer": observer_diagnostic}


def printed_observer_section(doc: Document, saved: Saved, figs: FigureRegistry) -> None:
    """The printed observer's runs: status, cause, eigenvalues, the weight-norm growth."""
    ids = saved.run_ids(group="printed-observer")
    if not ids:
        return
    doc.add(Heading(2, "The printed observer"),
            Para("A_c = [[4, 2], [1, 3]] as printed has eigenvalues 2 and 5 (erratum E-AC): the "
                 "observer error grows, and the run is stopped when the weight norm or the "
                 "state leaves its bound."),
            Table(_OBSERVER_HEADER + ["cause"],
                  [row + [saved.metrics[rid].get("cause") or "-"]
                   for row, rid in zip(observer_rows(saved, ids), ids, strict=True)]),
            figs.image("printed_observer", lambda: F.observer_figure(
                _runs(saved, ids), "printed observer: ||W-hat|| until divergence"),
                "||W-hat||_F of every printed-observer run (log scale); x marks where the run "
                "was stopped."))


def scenarios_section(doc: Document, saved: Saved, figs: FigureRegistry) -> None:
    """Every configuration overlaid, per scenario."""
    doc.add(Heading(2, "Every configuration, per scenario"))
    for scenario in dict.fromkeys(r["scenario"] for r in saved.summary["runs"].values()):
        ids = saved.run_ids(scenario=scenario, group="main")
        if ids:
            doc.add(figs.image(f"{scenario}_response", lambda ids=ids, sc=scenario:
                               F.scenario_response_figure(_runs(saved, ids), sc),
                               f"{scenario}: x, y, z (up), psi against the reference (dashed), "
                               "surge force and weight norm, every configuration."))


def errata_section(doc: Document, saved: Saved) -> None:
    """The errata the runs rely on (ids from each ``config.json``), with their summaries."""
    counts: dict[str, int] = {}
    for cfg in saved.configs.values():
        for eid in cfg.get("errata_in_force", []):
            counts[eid] = counts.get(eid, 0) + 1
    n = len(saved.configs)
    rows = [[f"`{eid}`", ERRATA.get(eid, "(unknown id)"), f"{k} of {n}"]
            for eid, k in counts.items()]
    doc.add(Heading(2, "Errata in force"),
            Para(f"Resolutions of the paper's inconsistencies that these runs depend on; the "
                 f"full text of each is in `{ERRATA_DOC}`."),
            Table(["id", "summary", "runs"], rows))


def _source_arg(source: str | None) -> str | None:
    if not source:
        return None
    for prefix in ("preset:", "file:"):
        if source.startswith(prefix):
            return source[len(prefix):]
    return source


def run_command(config: dict[str, Any], out: str) -> tuple[str, list[str]]:
    """``auv-testbed run ...`` rebuilt from ``config['sources']``, and what it cannot restore."""
    src = config.get("sources", {})
    args = ["auv-testbed", "run"]
    caveats = []
    for flag, axis in (("--scenario", "scenario"), ("--params", "vehicle"),
                       ("--gains", "gains"), ("--observer", "observer")):
        value = _source_arg(src.get(axis))
        if value is None:
            caveats.append(f"no source recorded for {axis}")
            continue
        args += [flag, value]
        if src[axis].startswith("preset:") and not _matches_preset(axis, value, config):
            caveats.append(f"{axis} differs from preset {value} (see config.json)")
    args += ["--controller", str(config.get("controller")), "--plant",
             str(config.get("plant", "analytic")), "--out", out]
    return " ".join(shlex.quote(a) for a in args), caveats


def _matches_preset(axis: str, name: str, config: dict[str, Any]) -> bool:
    from auv_mujoco import params as P
    from auv_mujoco.metrics import clean_json
    from auv_mujoco.scenarios import PAPER_SCENARIOS

    presets: Any = {"scenario": PAPER_SCENARIOS, "vehicle": P.VEHICLE_PRESETS,
                               "gains": P.GAIN_PRESETS, "observer": P.OBSERVER_PRESETS}[axis]
    if name not in presets:
        return False
    preset = presets[name]
    plain = preset.to_dict() if axis == "scenario" else P.to_dict(preset)
    return bool(clean_json(json.loads(json.dumps(plain))) == config.get(axis))


def commands_section(doc: Document, saved: Saved) -> None:
    """The exact commands that rerun the reproduction, rebuild this report, rerun each run."""
    out = shlex.quote(str(saved.name))
    plants = list(dict.fromkeys(c.get("plant", "analytic") for c in saved.configs.values()))
    plant_arg = "" if plants == ["analytic"] else " --plants " + " ".join(plants)
    lines, notes = [], []
    for rid in saved.run_ids():
        cmd, caveats = run_command(saved.configs[rid], f"rerun/{rid}")
        lines.append(cmd)
        if caveats:
            notes.append(f"`{rid}`: " + "; ".join(caveats))
    doc.add(Heading(2, "Rerun"),
            Para("The whole reproduction, then this report (rebuilt from the saved files):"),
            Code(f"auv-testbed reproduce --out {out}{plant_arg}\nauv-testbed report {out}"),
            Para("Each run on its own (add `--record FILE.rrd` for a Rerun recording, open it "
                 "with `auv-testbed view FILE.rrd`):"),
            Code("\n".join(lines)))
    if notes:
        doc.add(Para("Not restored by these commands: " + "; ".join(notes) + "."))


def build_document(saved: Saved, fig_dir: Path) -> Document:
    """All sections, in order; diagnostic figures are written into ``fig_dir``."""
    doc = Document()
    figs = FigureRegistry(fig_dir)
    provenance_section(doc, saved)
    audit_section(doc, saved)
    claims_section(doc, saved)
    failures_section(doc, saved, figs)
    printed_observer_section(doc, saved, figs)
    scenarios_section(doc, saved, figs)
    errata_section(doc, saved)
    commands_section(doc, saved)
    return doc


def write_report(out_dir: Path, *, shown_as: Path | None = None) -> Path:
    """(Re)build ``out_dir/report.md`` and ``out_dir/report.html`` from the saved files.

    Simulates nothing. Returns the path of ``report.md``. ``shown_as`` is the directory's name
    in the report's text (when ``out_dir`` is a temporary name). Raises :class:`ConfigError`
    when ``out_dir`` is not a reproduction output (no ``claims.json``, a run without config).
    """
    out_dir = Path(out_dir)
    saved = load_saved(out_dir)
    saved.shown_as = shown_as
    doc = build_document(saved, out_dir / FIGURE_DIR)
    md_path, html_path = out_dir / "report.md", out_dir / "report.html"
    with atomic_path(md_path) as tmp:
        tmp.write_text(render_markdown(doc, out_dir))
    with atomic_path(html_path) as tmp:
        tmp.write_text(render_html(doc, "auv-testbed reproduction report"))
    return md_path

"""Matplotlib figures of runs and of the reproduction, PNG and SVG, written atomically.

No pyplot and no global backend switch: every figure is a :class:`matplotlib.figure.Figure`
drawn by the Agg canvas, so the module is safe headless and in worker processes. Each
``*_figure`` function returns the Figure (tests compare ``line.get_ydata()`` with the
trajectory); each line carries a ``gid`` naming what it plots (e.g. ``"x"``, ``"x_d"``,
``"analytic:paper-corrected/paper-text:x"``).

Per run (:func:`run_figures`), in the manner of the paper's Figures 1-4 plus diagnostics:

==============  ===========================================================================
file stem       panels (units)
==============  ===========================================================================
disturbance     Delta_X, Delta_Y (N), Figure 1
response        x, y, z (m, up; depth = -z), psi (rad) against the reference; tau X, Y (N);
                ||W-hat||_F (-), Figures 2-4
sliding         S, s1, s2 per component, eqs. (16)-(17), symmetric-log scale
heave           the heave invariant Phi (N s) and z against z_d and the rest depth Phi/Z_w
tradeoff        e_x against -(beta k2 / (lam k1)) e_z and e_y against the same times e_psi:
                what S = 0 at rest imposes (needs the gains of ``config``)
attitude        roll, pitch (rad), when the plant records them
==============  ===========================================================================
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib import rc_context
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from auv_mujoco.atomic import atomic_path
from auv_mujoco.trajectory import Trajectory

FORMATS = ("png", "svg")
DPI = 110
DOF = ("x", "y", "z", "psi")
DOF_LABEL = {"x": "x (m)", "y": "y (m)", "z": "z (m, up; depth = -z)", "psi": "psi (rad)"}
TIME_LABEL = "t (s)"
REFERENCE_STYLE = {"color": "black", "linestyle": "--", "linewidth": 1.0}
PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
           "#17becf")
PLANT_STYLES = ("-", "--", ":", "-.")
#: matplotlib rc settings for every figure (typed Any: rc_context wants literal keys).
_RC: Any = {"font.size": 9.5, "axes.titlesize": 10, "axes.labelsize": 9.5, "legend.fontsize": 8.5,
       "svg.fonttype": "none", "svg.hashsalt": "auv-testbed", "axes.grid": True,
       "grid.alpha": 0.3}


@dataclass(frozen=True)
class RunData:
    """One saved run as the figures use it: label, trajectory and resolved configuration."""

    label: str
    trajectory: Trajectory
    config: dict[str, Any]


# --- saving -----------------------------------------------------------------------------------


def save_figure(fig: Figure, out_dir: Path, stem: str,
                formats: Sequence[str] = FORMATS) -> list[Path]:
    """Write ``out_dir/stem.<fmt>`` for each format, each atomically; returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    with rc_context(_RC):
        for fmt in formats:
            path = out_dir / f"{stem}.{fmt}"
            with atomic_path(path) as tmp:
                fig.savefig(tmp, format=fmt, dpi=DPI, metadata=_metadata(fmt))
            paths.append(path)
    return paths


def _metadata(fmt: str) -> dict[str, Any]:
    """No creation date, so that the same data give the same file."""
    if fmt == "svg":
        return {"Date": None}
    if fmt == "png":
        return {"Software": "auv-testbed (matplotlib)"}
    return {}


def _figure(nrows: int, ncols: int, width_in: float, height_in: float,
            title: str) -> tuple[Figure, np.ndarray]:
    """A constrained-layout figure (no overlapping labels) with its axes as a 2-D array."""
    with rc_context(_RC):
        fig = Figure(figsize=(width_in, height_in), layout="constrained")
        axes = np.atleast_2d(np.asarray(fig.subplots(nrows, ncols, squeeze=False)))
        fig.suptitle(title, fontsize=11)
    return fig, axes


def _style(ax: Axes, ylabel: str, *, xlabel: str = TIME_LABEL, title: str | None = None) -> None:
    with rc_context(_RC):
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        if title:
            ax.set_title(title)


def _legend(ax: Axes, **kwargs: Any) -> None:
    with rc_context(_RC):
        ax.legend(loc=kwargs.pop("loc", "best"), frameon=True, framealpha=0.85, **kwargs)


# --- per-run figures ---------------------------------------------------------------------------


def disturbance_figure(tr: Trajectory, title: str) -> Figure:
    """Figure 1 of the paper: the disturbance Delta applied, body frame (N)."""
    fig, axes = _figure(1, 1, 7.0, 3.2, f"{title}: disturbance")
    ax = axes[0, 0]
    ax.plot(tr.t, tr.disturbance[:, 0], color=PALETTE[0], label="Delta_X (surge)", gid="Delta_X")
    ax.plot(tr.t, tr.disturbance[:, 1], color=PALETTE[1], label="Delta_Y (sway)", gid="Delta_Y")
    _style(ax, "force (N, body frame)")
    _legend(ax, loc="upper right")
    return fig


def _dof_title(metrics: dict[str, Any] | None, dof: str) -> str:
    m = (metrics or {}).get("dof", {}).get(dof)
    if not m:
        return dof
    ts = m.get("settling_time_s")
    os_ = m.get("overshoot_pct")
    parts = [f"settling {'never' if ts is None else f'{ts:.1f} s'}"]
    if os_ is not None:
        parts.append(f"overshoot {os_:.1f} %")
    parts.append(f"final error {m['final_error']:.3g}")
    return f"{dof}: " + ", ".join(parts)


def response_figure(tr: Trajectory, metrics: dict[str, Any] | None, title: str) -> Figure:
    """Figures 2-4 of the paper: each DOF against its reference, tau and ||W-hat||."""
    fig, axes = _figure(3, 2, 10.0, 8.4, f"{title}: response")
    for i, d in enumerate(DOF):
        ax = axes.flat[i]
        ax.plot(tr.t, tr.eta[:, i], color=PALETTE[0], label=d, gid=d)
        ax.plot(tr.t, tr.eta_d[:, i], label=f"{d}_d (reference)", gid=f"{d}_d", **REFERENCE_STYLE)
        _style(ax, DOF_LABEL[d], title=_dof_title(metrics, d))
        _legend(ax)
    ax = axes.flat[4]
    ax.plot(tr.t, tr.tau[:, 0], color=PALETTE[0], label="X (surge)", gid="tau_X", linewidth=0.8)
    ax.plot(tr.t, tr.tau[:, 1], color=PALETTE[1], label="Y (sway)", gid="tau_Y", linewidth=0.8)
    _force_scale(ax, tr.tau)
    _style(ax, "tau (N, symmetric log)", title="control force")
    _legend(ax, loc="upper right")
    _weights_axes(axes.flat[5], tr)
    _mark_end(fig, tr)
    return fig


def _force_scale(ax: Axes, values: np.ndarray) -> None:
    """Symmetric-log y axis, linear up to the 95th percentile of ``|values|``.

    The start-up spike of a sliding-mode law is hundreds of times the steady force and would
    flatten the rest on a linear axis.
    """
    finite = np.abs(values[np.isfinite(values)])
    if finite.size == 0:
        return
    ax.set_yscale("symlog", linthresh=max(float(np.percentile(finite, 95)), 1e-3))


def _weights_axes(ax: Axes, tr: Trajectory) -> None:
    if np.all(np.isnan(tr.w_norm)):
        ax.text(0.5, 0.5, "no observer in this run", ha="center", va="center",
                transform=ax.transAxes)
        _style(ax, "||W-hat||_F (-)", title="NN weight norm")
        return
    ax.plot(tr.t, tr.w_norm, color=PALETTE[5], label="||W-hat||_F", gid="w_norm")
    _style(ax, "||W-hat||_F (-)", title="NN weight norm")


def _mark_end(fig: Figure, tr: Trajectory) -> None:
    if tr.status != "ok":
        fig.text(0.5, 0.005, f"run {tr.status}: {tr.cause}", ha="center", va="bottom",
                 color="#b00000", fontsize=9)


def sliding_figure(tr: Trajectory, title: str) -> Figure:
    """S, s1 and s2 (eqs. 16-17), per component, on a symmetric-log scale."""
    fig, axes = _figure(3, 1, 8.0, 7.2, f"{title}: sliding surfaces")
    rows = (("S", tr.S, ("S_1 (x-z)", "S_2 (y-psi)")), ("s1", tr.s1, ("s1_x", "s1_y")),
            ("s2", tr.s2, ("s2_z", "s2_psi")))
    for ax, (name, values, labels) in zip(axes[:, 0], rows, strict=True):
        for j in range(2):
            ax.plot(tr.t, values[:, j], color=PALETTE[j], label=labels[j], gid=f"{name}_{j + 1}",
                    linewidth=0.8)
        ax.set_yscale("symlog", linthresh=_linthresh(values))
        _style(ax, f"{name} (m/s, rad/s mixed)", title=name)
        _legend(ax, loc="upper right")
    return fig


def _linthresh(values: np.ndarray) -> float:
    finite = np.abs(values[np.isfinite(values)])
    if finite.size == 0 or float(np.max(finite)) == 0.0:
        return 1.0
    return max(float(np.max(finite)) * 1e-3, 1e-9)


def rest_depth(config: dict[str, Any] | None, phi: np.ndarray) -> np.ndarray | None:
    """``Phi / Z_w`` (m): the depth where the vehicle comes to rest while Phi holds its value."""
    if not config or "vehicle" not in config:
        return None
    z_w = float(config["vehicle"].get("Z_w", 0.0))
    return None if z_w == 0.0 else phi / z_w


def heave_figure(tr: Trajectory, title: str, config: dict[str, Any] | None = None) -> Figure:
    """The heave invariant Phi (N s) and the depth it implies, against the reference."""
    fig, axes = _figure(2, 1, 8.0, 5.6, f"{title}: heave invariant")
    ax = axes[0, 0]
    ax.plot(tr.t, tr.phi, color=PALETTE[4], label="Phi", gid="phi")
    drift = float(np.max(np.abs(tr.phi - tr.phi[0]))) if tr.n else float("nan")
    _style(ax, "Phi (N s)", title=f"Phi = Z_udot u + (m + Z_wdot) w + Z_w z + work; "
           f"max |Phi - Phi(0)| = {drift:.2g} N s")
    _phi_limits(ax, tr.phi)
    _legend(ax, loc="upper right")
    ax = axes[1, 0]
    ax.plot(tr.t, tr.eta[:, 2], color=PALETTE[0], label="z", gid="z")
    ax.plot(tr.t, tr.eta_d[:, 2], label="z_d (reference)", gid="z_d", **REFERENCE_STYLE)
    z_rest = rest_depth(config, tr.phi)
    if z_rest is not None:
        ax.plot(tr.t, z_rest, color=PALETTE[4], linestyle=":", linewidth=2.2, zorder=3,
                label="rest depth Phi/Z_w", gid="z_rest")
    _style(ax, DOF_LABEL["z"], title="Phi conserved: at rest z returns to Phi/Z_w")
    _legend(ax, loc="best")
    return fig


def _phi_limits(ax: Axes, phi: np.ndarray) -> None:
    """At least +/- 1 N s around Phi(0), so that round-off (1e-15 N s) does not look like drift."""
    finite = phi[np.isfinite(phi)]
    if finite.size == 0:
        return
    centre = float(finite[0])
    span = max(1.1 * float(np.max(np.abs(finite - centre))), 1.0)
    ax.set_ylim(centre - span, centre + span)
    ax.ticklabel_format(axis="y", useOffset=False)


def tradeoff_ratio(gains: dict[str, Any]) -> float:
    """``beta k2 / (lam k1)``: on S = 0 at rest, ``e_x = -ratio e_z`` and ``e_y = -ratio e_psi``."""
    return float(gains["beta"]) * float(gains["k2"]) / (float(gains["lam"]) * float(gains["k1"]))


def tradeoff_errors(tr: Trajectory, gains: dict[str, Any]) -> dict[str, np.ndarray]:
    """Errors e = eta - eta_d (m, rad) and the x, y errors that S = 0 at rest predicts."""
    e = tr.eta - tr.eta_d
    ratio = tradeoff_ratio(gains)
    return {"e_x": e[:, 0], "e_y": e[:, 1], "e_z": e[:, 2], "e_psi": e[:, 3],
            "pred_e_x": -ratio * e[:, 2], "pred_e_y": -ratio * e[:, 3]}


def tradeoff_figure(tr: Trajectory, gains: dict[str, Any], title: str) -> Figure:
    """What S = 0 at rest imposes: lam k1 e_x + beta k2 e_z = 0, lam k1 e_y + beta k2 e_psi = 0.

    Left: the whole run; right: the second half, zoomed on the steady errors.
    """
    ratio = tradeoff_ratio(gains)
    err = tradeoff_errors(tr, gains)
    fig, axes = _figure(2, 2, 10.0, 5.8, f"{title}: error trade-off on S = 0 "
                        f"(beta k2 / (lam k1) = {ratio:.3g})")
    half = tr.n // 2
    for row, (a, b) in enumerate((("x", "z"), ("y", "psi"))):
        for col, sl in enumerate((slice(None), slice(half, None))):
            ax = axes[row, col]
            suffix = "" if col == 0 else ":zoom"
            ax.plot(tr.t[sl], err[f"e_{a}"][sl], color=PALETTE[0], label=f"e_{a} (measured)",
                    gid=f"e_{a}{suffix}")
            ax.plot(tr.t[sl], err[f"pred_e_{a}"][sl], color=PALETTE[4], linestyle="--",
                    linewidth=1.6, label=f"-(beta k2 / (lam k1)) e_{b}", gid=f"pred_e_{a}{suffix}")
            where = "whole run" if col == 0 else "second half (zoom)"
            _style(ax, f"e_{a} (m)", title=f"e_{a} against what e_{b} forces: {where}")
            ax.ticklabel_format(axis="y", useOffset=False)
            _legend(ax, loc="lower right" if col == 0 else "best")
    return fig


def attitude_figure(tr: Trajectory, title: str) -> Figure | None:
    """Roll and pitch (rad) when the plant records them; None otherwise."""
    names = [k for k in ("roll", "pitch") if k in tr.extra]
    if not names:
        return None
    fig, axes = _figure(1, 1, 8.0, 3.2, f"{title}: attitude")
    ax = axes[0, 0]
    for j, name in enumerate(names):
        ax.plot(tr.t, tr.extra[name], color=PALETTE[2 + j], label=name, gid=name)
    _style(ax, "angle (rad)")
    _legend(ax, loc="upper right")
    return fig


def build_run_figures(tr: Trajectory, metrics: dict[str, Any] | None, title: str, *,
                      config: dict[str, Any] | None = None) -> dict[str, Figure]:
    """All figures of one run by file stem (see the module table); nothing is written."""
    figs = {
        "disturbance": disturbance_figure(tr, title),
        "response": response_figure(tr, metrics, title),
        "sliding": sliding_figure(tr, title),
        "heave": heave_figure(tr, title, config),
    }
    if config and "gains" in config:
        figs["tradeoff"] = tradeoff_figure(tr, config["gains"], title)
    attitude = attitude_figure(tr, title)
    if attitude is not None:
        figs["attitude"] = attitude
    return figs


def run_figures(out_dir: Path, trajectory: Trajectory, metrics: dict[str, Any], title: str, *,
                config: dict[str, Any] | None = None,
                formats: Sequence[str] = FORMATS) -> list[Path]:
    """Write the figures of one run into ``out_dir`` (PNG and SVG); returns the paths.

    ``config`` (the run's ``config.json``) adds the rest depth to the heave figure and the
    S = 0 trade-off figure, which needs the gains.
    """
    paths: list[Path] = []
    for stem, fig in build_run_figures(trajectory, metrics, title, config=config).items():
        paths += save_figure(fig, out_dir, stem, formats)
    return paths


# --- overlays of several runs ------------------------------------------------------------------


def label_styles(labels: Sequence[str]) -> dict[str, dict[str, Any]]:
    """Colour per ``vehicle/gains`` preset and line style per plant, for labels ``plant:v/g``."""
    plants = list(dict.fromkeys(lab.split(":", 1)[0] for lab in labels))
    presets = list(dict.fromkeys(lab.split(":", 1)[-1] for lab in labels))
    styles = {}
    for lab in labels:
        plant, preset = lab.split(":", 1) if ":" in lab else ("", lab)
        styles[lab] = {"color": PALETTE[presets.index(preset) % len(PALETTE)],
                       "linestyle": PLANT_STYLES[plants.index(plant) % len(PLANT_STYLES)]}
    return styles


def _display_label(label: str, several_plants: bool) -> str:
    return label if several_plants else label.split(":", 1)[-1]


def _several_plants(labels: Sequence[str]) -> bool:
    return len({lab.split(":", 1)[0] for lab in labels}) > 1


def _figure_legend(fig: Figure, ax: Axes, ncol: int) -> None:
    """One legend for the whole figure, below the panels (never over the data)."""
    handles, labels = ax.get_legend_handles_labels()
    with rc_context(_RC):
        fig.legend(handles, labels, loc="outside lower center", ncol=max(1, ncol), frameon=False)


def scenario_response_figure(runs: Sequence[RunData], scenario: str) -> Figure:
    """Each DOF of one scenario with every configuration overlaid, plus ||W-hat||."""
    labels = [r.label for r in runs]
    styles = label_styles(labels)
    several = _several_plants(labels)
    fig, axes = _figure(3, 2, 10.5, 9.0, f"{scenario}: every configuration against the reference")
    for i, d in enumerate(DOF):
        ax = axes.flat[i]
        for r in runs:
            tr = r.trajectory
            ax.plot(tr.t, tr.eta[:, i], linewidth=1.2, gid=f"{r.label}:{d}",
                    label=_display_label(r.label, several), **styles[r.label])
        if runs:
            tr0 = runs[0].trajectory
            ax.plot(tr0.t, tr0.eta_d[:, i], label="reference", gid=f"reference:{d}",
                    **REFERENCE_STYLE)
        _style(ax, DOF_LABEL[d], title=d)
    ax = axes.flat[4]
    for r in runs:
        ax.plot(r.trajectory.t, r.trajectory.tau[:, 0], linewidth=0.7, gid=f"{r.label}:tau_X",
                **styles[r.label])
    if runs:
        _force_scale(ax, np.concatenate([r.trajectory.tau[:, 0] for r in runs]))
    _style(ax, "tau X (N, symmetric log)", title="surge force X")
    ax = axes.flat[5]
    for r in runs:
        ax.plot(r.trajectory.t, r.trajectory.w_norm, linewidth=1.0, gid=f"{r.label}:w_norm",
                **styles[r.label])
    _style(ax, "||W-hat||_F (-)", title="NN weight norm")
    _figure_legend(fig, axes.flat[0], ncol=min(len(runs) + 1, 3))
    return fig


def observer_figure(runs: Sequence[RunData], title: str) -> Figure:
    """||W-hat||_F (log scale) of the runs, with the eigenvalues of each A_c; x marks divergence."""
    fig, axes = _figure(1, 1, 8.5, 4.2, title)
    ax = axes[0, 0]
    styles = label_styles([r.label for r in runs])
    for k, r in enumerate(runs):
        tr = r.trajectory
        eig = observer_eigenvalues(r.config)
        style = dict(styles[r.label])
        style["color"] = PALETTE[k % len(PALETTE)]
        ax.plot(tr.t, tr.w_norm, gid=f"{r.label}:w_norm", linewidth=1.2,
                label=f"{r.config.get('scenario', {}).get('name', '')} {r.label}: "
                f"eig(A_c) = {format_eigenvalues(eig)}", **style)
        if tr.status != "ok" and tr.n:
            ax.plot(tr.t[-1], tr.w_norm[-1], marker="x", markersize=8, color=style["color"],
                    linestyle="none")
    ax.set_yscale("log")
    _style(ax, "||W-hat||_F (-, log scale)")
    _figure_legend(fig, ax, ncol=1)
    return fig


def observer_eigenvalues(config: dict[str, Any]) -> np.ndarray:
    """Eigenvalues of the observer error matrix A_c of a run's configuration (1/s)."""
    a_c = np.array(config["observer"]["a_c"], dtype=float)
    eig = np.linalg.eigvals(a_c)
    return eig[np.lexsort((eig.imag, eig.real))]


def format_eigenvalues(eig: np.ndarray) -> str:
    """``-5, -2`` or ``1 +/- 2j``, three significant digits."""
    if np.all(np.abs(eig.imag) < 1e-12):
        return ", ".join(f"{v:.3g}" for v in eig.real)
    return ", ".join(f"{v.real:.3g}{v.imag:+.3g}j" for v in eig)


def heave_overlay_figure(runs: Sequence[RunData], title: str) -> Figure:
    """Phi (N s) and z against z_d and the rest depth Phi/Z_w, one colour per run."""
    fig, axes = _figure(2, 1, 8.5, 6.0, title)
    styles = label_styles([r.label for r in runs])
    several = _several_plants([r.label for r in runs])
    for r in runs:
        tr, st = r.trajectory, styles[r.label]
        axes[0, 0].plot(tr.t, tr.phi, gid=f"{r.label}:phi", **st)
        axes[1, 0].plot(tr.t, tr.eta[:, 2], gid=f"{r.label}:z",
                        label=_display_label(r.label, several), **st)
        z_rest = rest_depth(r.config, tr.phi)
        if z_rest is not None:
            axes[1, 0].plot(tr.t, z_rest, color=st["color"], linestyle=":", linewidth=1.8,
                            gid=f"{r.label}:z_rest")
    if runs:
        tr0 = runs[0].trajectory
        axes[1, 0].plot(tr0.t, tr0.eta_d[:, 2], label="z_d (reference)", gid="reference:z",
                        **REFERENCE_STYLE)
    axes[1, 0].plot([], [], color="grey", linestyle=":", linewidth=1.8,
                    label="rest depth Phi/Z_w (dotted)")
    _style(axes[0, 0], "Phi (N s)", title="heave invariant Phi (conserved: no heave input, "
           "no restoring force)")
    if runs:
        _phi_limits(axes[0, 0], np.concatenate([r.trajectory.phi for r in runs]))
    _style(axes[1, 0], DOF_LABEL["z"], title="depth: z returns to the rest depth Phi/Z_w")
    _figure_legend(fig, axes[1, 0], ncol=min(len(runs) + 2, 3))
    return fig


def tradeoff_overlay_figure(runs: Sequence[RunData], title: str) -> Figure:
    """e_x, e_y (solid) against -(beta k2/(lam k1)) e_z, e_psi (dashed), one colour per run."""
    fig, axes = _figure(2, 1, 8.5, 6.0, title)
    several = _several_plants([r.label for r in runs])
    for k, r in enumerate(runs):
        err = tradeoff_errors(r.trajectory, r.config["gains"])
        color = PALETTE[k % len(PALETTE)]
        ratio = tradeoff_ratio(r.config["gains"])
        name = f"{_display_label(r.label, several)} (ratio {ratio:.3g})"
        for ax, a in zip(axes[:, 0], ("x", "y"), strict=True):
            ax.plot(r.trajectory.t, err[f"e_{a}"], color=color, gid=f"{r.label}:e_{a}",
                    label=name if a == "x" else None)
            ax.plot(r.trajectory.t, err[f"pred_e_{a}"], color=color, linestyle="--",
                    gid=f"{r.label}:pred_e_{a}")
    axes[0, 0].plot([], [], color="grey", linestyle="--",
                    label="predicted on S = 0: -(beta k2/(lam k1)) e_z or e_psi (dashed)")
    _style(axes[0, 0], "e_x (m)", title="e_x (solid) against -(beta k2/(lam k1)) e_z (dashed)")
    _style(axes[1, 0], "e_y (m)", title="e_y (solid) against -(beta k2/(lam k1)) e_psi (dashed)")
    _figure_legend(fig, axes[0, 0], ncol=min(len(runs) + 1, 2))
    return fig


def sliding_gain_matrix(config: dict[str, Any]) -> np.ndarray | None:
    """``lam g1 + beta g2`` (eq. 14, 17) of a run's vehicle and gains; None when singular."""
    from auv_mujoco.model4dof import model_arrays
    from auv_mujoco.params import VehicleParams

    try:
        arrays = model_arrays(VehicleParams(**config["vehicle"]))
    except (np.linalg.LinAlgError, TypeError, ValueError):
        return None
    g = config["gains"]
    return float(g["lam"]) * arrays.g1 + float(g["beta"]) * arrays.g2


def reaching_demand(tr: Trajectory, config: dict[str, Any]) -> np.ndarray | None:
    """``||(lam g1 + beta g2) Delta(t)||_2`` per sample, from the body-frame Delta applied."""
    g = sliding_gain_matrix(config)
    if g is None:
        return None
    return np.linalg.norm(tr.disturbance @ g.T, axis=1)


def reaching_figure(runs: Sequence[RunData], title: str) -> Figure:
    """The reaching condition: sigma (dashed) against ||(lam g1 + beta g2) Delta||, and ||S||."""
    fig, axes = _figure(2, 1, 8.5, 6.0, title)
    several = _several_plants([r.label for r in runs])
    for k, r in enumerate(runs):
        tr, color = r.trajectory, PALETTE[k % len(PALETTE)]
        demand = reaching_demand(tr, r.config)
        sigma = float(r.config["gains"]["sigma"])
        if demand is not None:
            axes[0, 0].plot(tr.t, demand, color=color, gid=f"{r.label}:demand",
                            label=f"{_display_label(r.label, several)}")
        axes[0, 0].axhline(sigma, color=color, linestyle="--", linewidth=1.0)
        axes[1, 0].plot(tr.t, np.linalg.norm(tr.S, axis=1), color=color, linewidth=0.8,
                        gid=f"{r.label}:S_norm")
    axes[0, 0].plot([], [], color="grey", linestyle="--", label="sigma (dashed)")
    _style(axes[0, 0], "||(lam g1 + beta g2) Delta|| (S units/s, log)",
           title="reaching condition: sigma must exceed the disturbance as S sees it")
    axes[0, 0].set_yscale("log")
    _style(axes[1, 0], "||S|| (log)", title="S stays away from 0 where the demand exceeds sigma")
    axes[1, 0].set_yscale("log")
    _figure_legend(fig, axes[0, 0], ncol=min(len(runs) + 1, 3))
    return fig


# --- reproduction ------------------------------------------------------------------------------


def load_run(run_root: Path, run_id: str, label: str) -> RunData:
    """Read ``run_root/run_id/{trajectory.npz, config.json}``."""
    import json

    directory = Path(run_root) / run_id
    config = json.loads((directory / "config.json").read_text())
    return RunData(label, Trajectory.load_npz(directory / "trajectory.npz"), config)


def build_reproduce_figures(summary: dict[str, Any], run_root: Path) -> dict[str, Figure]:
    """Per scenario every configuration overlaid, and the printed-observer runs; by file stem."""
    runs = {rid: r for rid, r in summary["runs"].items() if r["metrics"]["status"] != "unrepresentable"}
    scenarios = list(dict.fromkeys(r["scenario"] for r in runs.values()))
    figs: dict[str, Figure] = {}
    for scenario in scenarios:
        main = [load_run(run_root, rid, r["label"]) for rid, r in runs.items()
                if r["scenario"] == scenario and r["group"] == "main"]
        if main:
            figs[f"{scenario}_response"] = scenario_response_figure(main, scenario)
    printed = [load_run(run_root, rid, r["label"]) for rid, r in runs.items()
               if r["group"] == "printed-observer"]
    if printed:
        figs["printed_observer"] = observer_figure(
            printed, "printed observer A_c = [[4, 2], [1, 3]]: ||W-hat|| until divergence")
    return figs


def reproduce_figures(out_dir: Path, summary: dict[str, Any], run_root: Path, *,
                      formats: Sequence[str] = FORMATS) -> list[Path]:
    """Write the reproduction's figures into ``out_dir`` (PNG and SVG); returns the paths.

    ``summary`` is ``claims.json``; trajectories are read from
    ``run_root/<run_id>/trajectory.npz``.
    """
    paths: list[Path] = []
    for stem, fig in build_reproduce_figures(summary, run_root).items():
        paths += save_figure(fig, out_dir, stem, formats)
    return paths


"""The ``auv-testbed`` command line.

Bad input (unknown names, malformed files, non-physical values, unwritable paths) is reported
as one line on stderr with exit status 2 and no traceback; nothing is left half-written.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from auv_mujoco import params as P
from auv_mujoco.errors import ConfigError

PROG = "auv-testbed"
CONTROLLER_NAMES = ("adaptive-hsmc", "ideal-hsmc", "pid", "smc")


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, exit status 2."""

    def error(self, message: str) -> NoReturn:
        """Print ``message`` on one line and exit with status 2."""
        sys.stderr.write(f"{PROG}: error: {message} (see {self.prog} --help)\n")
        raise SystemExit(2)


def _add_param_options(p: argparse.ArgumentParser, *, gains_required: bool) -> None:
    p.add_argument("--params", required=True, metavar="NAME|FILE",
                   help="vehicle parameters: paper-printed, paper-corrected, or a TOML file")
    p.add_argument("--gains", required=gains_required, default="paper-text", metavar="NAME|FILE",
                   help="HSMC gains: paper-text (Sec. 4), paper-table (Table 2), or a TOML file"
                   + ("" if gains_required else " (default: paper-text)"))
    p.add_argument("--observer", default=P.DEFAULT_OBSERVER, metavar="NAME|FILE",
                   help="NN observer: paper-corrected (default, A_c negated, erratum E-AC), "
                   "paper-printed, or a TOML file")


def build_parser() -> argparse.ArgumentParser:
    """The parser with all subcommands."""
    parser = _Parser(prog=PROG, description=(
        "Validation testbed for underwater-vehicle controllers: reruns the experiments of "
        "Vu et al. 2021 (adaptive hierarchical sliding-mode control with an NN observer) and "
        "sets each claim of the paper beside what is measured."))
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run = sub.add_parser("run", help="run one scenario and write trajectory, config and metrics",
                         description="Simulate one closed-loop scenario. Writes DIR/trajectory.npz, "
                         "DIR/config.json and DIR/metrics.json.")
    run.add_argument("--scenario", required=True, metavar="NAME|FILE",
                     help="paper-s1, paper-s2, paper-s3, or a scenario TOML file (docs/scenarios.md)")
    _add_param_options(run, gains_required=True)
    run.add_argument("--controller", required=True, choices=CONTROLLER_NAMES,
                     help="adaptive-hsmc (NN estimate of f2), ideal-hsmc (the model's f2), or the "
                     "baselines pid (body-frame PID) and smc (conventional sliding mode)")
    run.add_argument("--plant", default="analytic",
                     help="analytic (default), mujoco-4dof (matched) or mujoco-6dof (independent)")
    run.add_argument("--pid-gains", default="baseline-pid", metavar="NAME|FILE",
                     help="gains of --controller pid (default: baseline-pid)")
    run.add_argument("--smc-gains", default="baseline-smc", metavar="NAME|FILE",
                     help="gains of --controller smc (default: baseline-smc)")
    run.add_argument("--out", required=True, type=Path, metavar="DIR", help="output directory")
    run.add_argument("--record", type=Path, default=None, metavar="FILE.rrd",
                     help="also write a Rerun recording (open it with `auv-testbed view FILE.rrd`)")
    run.add_argument("--figures", action="store_true", help="also write figures to DIR/figures")
    run.add_argument("--via-dm-control", action="store_true",
                     help="drive a MuJoCo plant through the dm-control task (same result, slower)")

    audit = sub.add_parser("audit", help="check a parameter set for the model's structural properties",
                           description="Generic checks of the model and controller for any "
                           "parameter set. Exit 0 when every check passes, 1 when any fails.")
    _add_param_options(audit, gains_required=False)
    audit.add_argument("--scenario", default="paper-s2", metavar="NAME|FILE",
                       help="scenario for the heave and reaching checks (default: paper-s2)")
    audit.add_argument("--json", action="store_true", help="print JSON instead of a table")

    rep = sub.add_parser("reproduce", help="rerun the paper's experiments and judge its claims",
                         description="Runs S1-S3 x {paper-printed, paper-corrected} x "
                         "{paper-text, paper-table} with the adaptive HSMC, plus each scenario "
                         "with the printed observer, in parallel; writes claims.md, claims.json "
                         "and one directory per run.")
    rep.add_argument("--out", type=Path, default=Path("runs/reproduce"), metavar="DIR",
                     help="output directory (default: runs/reproduce)")
    rep.add_argument("--workers", type=int, default=None, metavar="N",
                     help="worker processes (default: the number of cores)")
    rep.add_argument("--plants", nargs="+", default=["analytic", "mujoco-4dof", "mujoco-6dof"],
                     metavar="PLANT", help="plants to run (default: analytic mujoco-4dof mujoco-6dof)")
    rep.add_argument("--no-artifacts", action="store_true",
                     help="skip recordings, figures and the report (claims tables only)")

    xval = sub.add_parser("crossval", help="cross-validate the analytic model against the MuJoCo plants",
                          description="(a) the same prescribed open-loop tau(t) on analytic and "
                          "mujoco-4dof, (b) the closed loop on both, (c) the same against "
                          "mujoco-6dof (reported, not asserted), (d) a time-step convergence table. "
                          "Writes the JSON and figures beside it.")
    xval.add_argument("--scenario", required=True, metavar="NAME|FILE", help="scenario (name or TOML)")
    _add_param_options(xval, gains_required=False)
    xval.add_argument("--controller", default="adaptive-hsmc", choices=CONTROLLER_NAMES,
                      help="controller of the closed-loop part (default: adaptive-hsmc)")
    xval.add_argument("--json", type=Path, default=None, metavar="FILE",
                      help="output JSON (default: runs/crossval/<scenario>__<params>/crossval.json); "
                      "the figures are written beside it")

    report = sub.add_parser("report", help="rebuild the report of a reproduction without simulating",
                            description="Rebuild DIR/report.md and DIR/report.html from the runs, "
                            "metrics and claims saved in DIR by `auv-testbed reproduce`.")
    report.add_argument("directory", type=Path, metavar="DIR", help="a reproduce output directory")

    view = sub.add_parser("view", help="open a Rerun recording",
                          description="Start the Rerun viewer on FILE.rrd where a display exists; "
                          "otherwise print how to open it.")
    view.add_argument("recording", type=Path, metavar="FILE.rrd")
    sweep = sub.add_parser("sweep", help="run a robustness campaign (Monte-Carlo draws, gain grids)",
                           description="Run or resume the campaign described by CAMPAIGN.toml "
                           "(docs/campaigns.md). Finished runs are kept when interrupted; rerun the "
                           "same command to resume.")
    sweep.add_argument("campaign", type=Path, metavar="CAMPAIGN.toml", help="campaign file")
    sweep.add_argument("--out", type=Path, default=None, metavar="DIR",
                       help="output directory (default: runs/campaigns/<name>)")
    sweep.add_argument("--workers", type=int, default=None, metavar="N",
                       help="local worker processes (default: the number of cores)")
    sweep.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="run on Dask: a scheduler address (tcp://host:8786), or 'local' to start "
                       "a LocalCluster with --workers workers")
    return parser


def _cmd_sweep(args: argparse.Namespace) -> int:
    from auv_mujoco.campaign import CampaignInterrupted, run_campaign
    from auv_mujoco.campaign_spec import load_campaign

    spec = load_campaign(args.campaign)
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers must be at least 1, got {args.workers}")
    out = args.out or Path("runs") / "campaigns" / spec.name
    try:
        summary = run_campaign(spec, out, workers=args.workers, scheduler=args.scheduler)
    except CampaignInterrupted as exc:
        sys.stderr.write(f"{PROG}: {exc} (log: {out}/runs.jsonl)\n")
        return 130
    print((out / "summary.md").read_text())
    print(f"{summary['finished_runs']} of {summary['total_runs']} runs; summary: {out}/summary.md")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from auv_mujoco.atomic import commit_output_dir, discard_output_dir, prepare_output_dir
    from auv_mujoco.experiment import execute, write_run
    from auv_mujoco.plants import PLANT_FACTORIES
    from auv_mujoco.runner import RunSpec
    from auv_mujoco.scenarios import resolve_scenario

    scenario, sc_src = resolve_scenario(args.scenario)
    vehicle, v_src = P.resolve(P.VehicleParams, args.params)
    gains, g_src = P.resolve(P.HsmcGains, args.gains)
    observer, o_src = P.resolve(P.ObserverParams, args.observer)
    pid, pid_src = P.resolve(P.PidGains, args.pid_gains)
    smc, smc_src = P.resolve(P.SmcGains, args.smc_gains)
    if args.plant not in PLANT_FACTORIES:
        raise ConfigError(f"unknown plant '{args.plant}': expected one of {', '.join(PLANT_FACTORIES)}")
    sources = {"scenario": sc_src, "vehicle": v_src, "gains": g_src, "observer": o_src}
    sources.update({"pid_gains": pid_src} if args.controller == "pid" else {})
    sources.update({"smc_gains": smc_src} if args.controller == "smc" else {})
    spec = RunSpec(scenario=scenario, vehicle=vehicle, gains=gains, observer=observer,
                   controller=args.controller, plant=args.plant, pid_gains=pid, smc_gains=smc,
                   sources=sources)
    if args.via_dm_control and not args.plant.startswith("mujoco"):
        raise ConfigError(f"--via-dm-control needs a MuJoCo plant, not '{args.plant}'")
    if args.record is not None:
        if args.record.suffix != ".rrd":
            raise ConfigError(f"--record {args.record}: the file name must end in .rrd")
        if not args.record.absolute().parent.is_dir():
            raise ConfigError(f"cannot write recording {args.record}: no such directory")
    tmp = prepare_output_dir(args.out)
    record_tmp = None if args.record is None else tmp / "recording.rrd"
    try:
        result = execute(spec, via_dm_control=args.via_dm_control)
        write_run(tmp, result, recording=record_tmp, figures=args.figures)
        if record_tmp is not None:
            os.replace(record_tmp, args.record)
        commit_output_dir(tmp, args.out)
    except BaseException:
        discard_output_dir(tmp)
        raise
    m = result.metrics
    end = "" if m["status"] == "ok" else f": {m['cause']}"
    print(f"{m['status']}{end}; t_end = {m['t_end']:.3f} s, wall {result.wall_s:.2f} s -> {args.out}")
    return 0


def _cmd_audit(args: argparse.Namespace) -> int:
    from auv_mujoco import audit
    from auv_mujoco.scenarios import resolve_scenario

    vehicle, _ = P.resolve(P.VehicleParams, args.params)
    gains, _ = P.resolve(P.HsmcGains, args.gains)
    observer, _ = P.resolve(P.ObserverParams, args.observer)
    scenario, _ = resolve_scenario(args.scenario)
    report = audit.run_audit(vehicle, gains, observer, scenario)
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
    else:
        print(audit.format_table(report))
    return 0 if report.passed else 1


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from auv_mujoco.plants import PLANT_FACTORIES
    from auv_mujoco.reproduce import run_reproduce

    for plant in args.plants:
        if plant not in PLANT_FACTORIES:
            raise ConfigError(f"unknown plant '{plant}': expected one of {', '.join(PLANT_FACTORIES)}")
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers must be at least 1, got {args.workers}")
    start = time.perf_counter()
    summary = run_reproduce(args.out, plants=args.plants, workers=args.workers,
                            artifacts=not args.no_artifacts)
    held = sum(r["verdict"] == "holds" for row in summary["claims"] for r in row["results"].values())
    total = sum(len(row["results"]) for row in summary["claims"])
    print((args.out / "claims.md").read_text())
    report = "" if args.no_artifacts else f", {args.out}/report.html"
    print(f"{held} of {total} claim checks hold; {len(summary['runs'])} runs in "
          f"{time.perf_counter() - start:.1f} s. Results: {args.out}/claims.md{report}")
    return 0


def _cmd_crossval(args: argparse.Namespace) -> int:
    from auv_mujoco.atomic import write_json
    from auv_mujoco.crossval import run_crossval, summary, write_crossval_figures
    from auv_mujoco.metrics import clean_json
    from auv_mujoco.scenarios import resolve_scenario

    scenario, _ = resolve_scenario(args.scenario)
    vehicle, _ = P.resolve(P.VehicleParams, args.params)
    gains, _ = P.resolve(P.HsmcGains, args.gains)
    observer, _ = P.resolve(P.ObserverParams, args.observer)
    default = Path("runs") / "crossval" / f"{scenario.name}__{Path(args.params).stem}" / "crossval.json"
    path = args.json or default
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"cannot write {path}: {exc.strerror or exc}") from None
    result = run_crossval(scenario, vehicle, gains=gains, observer=observer, controller=args.controller)
    figures = write_crossval_figures(result, path.parent)
    data = clean_json(summary(result))
    write_json(path, data)
    for part in ("open_loop", "closed_loop"):
        for plant, entry in data[part].items():
            worst = max(entry["max_abs"][k] for k in ("x", "y", "z"))
            print(f"{part:11s} {plant:12s} max position error vs analytic {worst:.3g} m, "
                  f"yaw {entry['max_abs']['psi']:.3g} rad"
                  f"{'' if entry.get('asserted') else ' (independent physics: reported)'}")
    for row in data["convergence"]:
        print(f"convergence dt = {row['physics_dt_s']:.4f} s: mujoco-4dof vs reference "
              f"{row['mujoco_vs_reference_pos_m']:.3g} m, "
              f"vs analytic {row['mujoco_vs_analytic_pos_m']:.3g} m")
    for plant, reasons in data["unrepresentable"].items():
        print(f"{plant}: unrepresentable: {'; '.join(reasons)}")
    print(f"wrote {path} and {', '.join(str(f) for f in figures)}")
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from auv_mujoco.report import write_report

    if not (args.directory / "claims.json").exists():
        raise ConfigError(f"{args.directory}: not a reproduce output directory (no claims.json)")
    path = write_report(args.directory)
    print(f"report: {path} and {path.with_suffix('.html')}")
    return 0


def _cmd_view(args: argparse.Namespace) -> int:
    from auv_mujoco.recording import open_viewer

    if not args.recording.is_file():
        raise ConfigError(f"{args.recording}: no such recording")
    return open_viewer(args.recording)


COMMANDS = {"run": _cmd_run, "audit": _cmd_audit, "reproduce": _cmd_reproduce, "sweep": _cmd_sweep,
            "crossval": _cmd_crossval, "report": _cmd_report, "view": _cmd_view}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``auv-testbed``; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except ConfigError as exc:
        sys.stderr.write(f"{PROG}: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted\n")
        return 130
    except BrokenPipeError:  # e.g. piped into `head`: stop quietly
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - keep Python from flushing into the pipe
        return 0


if __name__ == "__main__":
    raise SystemExit(main())

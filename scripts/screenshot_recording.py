"""Screenshot a Rerun recording of a run, opened in the native Rerun viewer, headless.

Works with no display and no GPU: the viewer (``rerun`` from rerun-sdk, 0.41) runs under a
virtual X server (Xvfb) and renders with lavapipe, Mesa's software Vulkan driver; the viewer's own
``--screenshot-to`` writes the PNG once the recording has loaded, then the viewer quits.
Needs, on Debian 12 (as root)::

    apt-get update
    apt-get install -y --no-install-recommends xvfb mesa-vulkan-drivers libvulkan1

Then, from the repository root, with the project's virtualenv::

    .venv/bin/python scripts/screenshot_recording.py      # -> docs/figures/recording_screenshot.png

records ``paper-s1`` (paper-corrected parameters, paper-text gains, adaptive-hsmc) with
``auv-testbed run --record`` into a temporary folder, then screenshots it. ``--rrd FILE.rrd``
screenshots an existing recording instead, with the blueprint stored in it.

For the screenshot the recording's default blueprint (3D scene beside tabs of time series) is
sent with three changes, so that the picture shows the whole run: the side panels are collapsed,
the time cursor follows the end of the data (the vehicle is drawn at its final pose), and the
time axis of every time-series view is pinned to the whole run (in follow mode the viewer would
otherwise show only the last seconds). ``--as-recorded`` keeps the blueprint unchanged.

Notes on what does not work here: software OpenGL (``WGPU_BACKEND=gl``, llvmpipe) stops the
viewer with "Adapter does not support drawing to texture format R32Float"; grabbing the Xvfb
screen (``xwd``/``import``) gives a black frame even with Vulkan, since the software swapchain
is never composited; ``rerun --headless`` without X takes the screenshot before the data has
loaded (empty plots). The viewer gets private XDG folders with analytics disabled, listens on
127.0.0.1 only, and every process started here is stopped on exit.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parent.parent
DEFAULT_OUT = REPO / "docs" / "figures" / "recording_screenshot.png"
BIN = Path(sys.executable).parent


def _exe(name: str) -> str:
    beside = BIN / name
    if beside.exists():
        return str(beside)
    found = shutil.which(name)
    if found is None:
        sys.exit(f"{name}: not found next to {sys.executable} nor on PATH")
    return found


class Processes:
    """Background processes, each in its own session, stopped (whole group) on close."""

    def __init__(self) -> None:
        self.procs: list[subprocess.Popen[Any]] = []

    def start(self, cmd: list[str], **kw: Any) -> subprocess.Popen[Any]:
        proc = subprocess.Popen(cmd, start_new_session=True, **kw)
        self.procs.append(proc)
        return proc

    def close(self) -> None:
        for proc in reversed(self.procs):
            _stop(proc)
        self.procs.clear()


def _stop(proc: subprocess.Popen[Any], grace_s: float = 5.0) -> None:
    if proc.poll() is None:
        _killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(grace_s)
        except subprocess.TimeoutExpired:
            pass
    # The ``rerun`` entry point is a Python wrapper around the viewer binary: stop its group
    # even when the wrapper has already exited, so that no child is left behind.
    _killpg(proc.pid, signal.SIGKILL)
    proc.wait()


def _killpg(pgid: int, sig: int) -> None:
    try:
        os.killpg(pgid, sig)
    except ProcessLookupError:
        pass


def record(tmp: Path, args: argparse.Namespace) -> tuple[Path, Path]:
    run_dir, rrd = tmp / "run", tmp / "recording.rrd"
    cmd = [_exe("auv-testbed"), "run", "--scenario", args.scenario, "--params", args.params,
           "--gains", args.gains, "--controller", args.controller,
           "--out", str(run_dir), "--record", str(rrd)]
    print("+", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, cwd=REPO)
    return run_dir, rrd


def screenshot_blueprint(run_dir: Path, path: Path) -> None:
    """The recording's default blueprint, set up to show the whole run (see the module doc)."""
    import rerun.blueprint as rrb

    from auv_mujoco.recording import APPLICATION_ID, TIMELINE, default_blueprint
    from auv_mujoco.trajectory import Trajectory

    tr = Trajectory.load_npz(run_dir / "trajectory.npz")
    bp = default_blueprint(tr)
    whole_run = rrb.TimeAxis(view_range=rrb.TimeRange(
        start=rrb.TimeRangeBoundary.absolute(seconds=float(tr.t[0])),
        end=rrb.TimeRangeBoundary.absolute(seconds=float(tr.t[-1]))))

    def pin(node: Any) -> None:
        if isinstance(node, rrb.TimeSeriesView):
            node.properties["TimeAxis"] = whole_run
        for child in getattr(node, "contents", None) or ():
            if not isinstance(child, str):
                pin(child)

    pin(bp.root_container)
    rrb.Blueprint(
        bp.root_container,
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline=TIMELINE, play_state="following", state="collapsed"),
    ).save(APPLICATION_ID, str(path))


def start_xvfb(procs: Processes, size: str, log: Path) -> str:
    """Start Xvfb on a free display; return it (``:N``) once the server accepts clients."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        sys.exit("Xvfb not found: apt-get install -y --no-install-recommends xvfb")
    read_fd, write_fd = os.pipe()
    with log.open("w") as out:
        proc = procs.start([xvfb, "-displayfd", str(write_fd), "-screen", "0", f"{size}x24",
                            "-nolisten", "tcp"],
                           pass_fds=(write_fd,), stdout=out, stderr=subprocess.STDOUT)
    os.close(write_fd)
    with os.fdopen(read_fd) as r:
        number = r.readline().strip()  # Xvfb writes the display number when it is ready
    if not number:
        proc.wait(5)
        sys.exit(f"Xvfb did not start (exit {proc.returncode}); see {log}:\n{log.read_text()}")
    return f":{number}"


def viewer_env(tmp: Path, display: str) -> dict[str, str]:
    env = dict(os.environ)
    for var in ("WAYLAND_DISPLAY", "LIBGL_ALWAYS_SOFTWARE"):
        env.pop(var, None)
    env.update(DISPLAY=display, WGPU_BACKEND="vulkan",
               VK_ICD_FILENAMES=env.get("VK_ICD_FILENAMES", _lavapipe_icd()),
               XDG_CONFIG_HOME=str(tmp / "config"), XDG_DATA_HOME=str(tmp / "data"),
               XDG_CACHE_HOME=str(tmp / "cache"), XDG_RUNTIME_DIR=str(tmp / "runtime"))
    (tmp / "runtime").mkdir(mode=0o700, exist_ok=True)
    return env


def _lavapipe_icd() -> str:
    for icd in sorted(Path("/usr/share/vulkan/icd.d").glob("lvp_icd*.json")):
        return str(icd)
    sys.exit("lavapipe not found: apt-get install -y --no-install-recommends mesa-vulkan-drivers")


def take_screenshot(procs: Processes, env: dict[str, str], sources: list[Path], png: Path,
                    args: argparse.Namespace, log: Path) -> None:
    rerun = _exe("rerun")
    subprocess.run([rerun, "analytics", "disable"], env=env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    cmd = [rerun, "--bind", "127.0.0.1", "--port", "auto", "--renderer", "vulkan",
           "--window-size", args.window_size, "--hide-welcome-screen",
           "--screenshot-to", str(png), *map(str, sources)]
    print("+", " ".join(cmd), flush=True)
    with log.open("w") as out:
        proc = procs.start(cmd, env=env, stdout=out, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + args.timeout
    while proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.5)
    if proc.poll() is None or proc.returncode != 0 or not png.exists():
        what = "timed out" if proc.poll() is None else f"exit {proc.returncode}"
        tail = "\n".join(log.read_text(errors="replace").splitlines()[-25:])
        sys.exit(f"rerun {what}, no screenshot; last lines of {log}:\n{tail}")


def finish(png: Path, out: Path, full_res: bool, window_size: str) -> None:
    from PIL import Image

    with Image.open(png) as shot:
        im: Image.Image = shot.convert("RGB")
    lo, hi = zip(*im.getextrema(), strict=True)
    if max(hi) - min(lo) < 32:  # e.g. the black frame of a swapchain that was never shown
        sys.exit(f"the screenshot {png} is blank (pixel range {lo}..{hi})")
    if not full_res:  # the viewer renders at 2 pixels per point; keep one, like the window
        w, h = (int(v) for v in window_size.split("x"))
        if im.size != (w, h):
            im = im.resize((w, h), Image.Resampling.LANCZOS)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    im.save(tmp, format="PNG", optimize=True)
    os.replace(tmp, out)
    print(f"{out}: {im.size[0]}x{im.size[1]}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    ap.add_argument("--rrd", type=Path, default=None,
                    help="screenshot this recording (with its own blueprint) instead of making one")
    ap.add_argument("--scenario", default="paper-s1")
    ap.add_argument("--params", default="paper-corrected")
    ap.add_argument("--gains", default="paper-text")
    ap.add_argument("--controller", default="adaptive-hsmc")
    ap.add_argument("--as-recorded", action="store_true",
                    help="keep the recording's blueprint as it is (panels open, cursor at the start)")
    ap.add_argument("--window-size", default="1600x1000", help="viewer size in points, WxH")
    ap.add_argument("--full-res", action="store_true", help="keep the viewer's 2x pixels")
    ap.add_argument("--timeout", type=float, default=180.0, help="seconds to wait for the viewer")
    ap.add_argument("--keep-tmp", action="store_true", help="keep the temporary folder (logs)")
    args = ap.parse_args()

    procs = Processes()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    signal.signal(signal.SIGHUP, lambda *_: sys.exit(129))
    tmp = Path(tempfile.mkdtemp(prefix="rrd_screenshot_"))
    try:
        if args.rrd is not None:
            sources = [args.rrd.resolve()]
        else:
            run_dir, rrd = record(tmp, args)
            sources = [rrd]
            if not args.as_recorded:
                rbl = tmp / "screenshot.rbl"
                screenshot_blueprint(run_dir, rbl)
                sources.append(rbl)
        display = start_xvfb(procs, args.window_size, tmp / "xvfb.log")
        png = tmp / "screenshot.png"
        take_screenshot(procs, viewer_env(tmp, display), sources, png, args, tmp / "rerun.log")
        finish(png, args.out, args.full_res, args.window_size)
    finally:
        procs.close()
        if args.keep_tmp:
            print(f"kept {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()

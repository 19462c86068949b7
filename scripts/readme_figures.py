"""Regenerate the figures shown in README.md from a reproduction.

    auv-testbed reproduce --out runs/reproduce
    python scripts/readme_figures.py runs/reproduce

copies the S1 overlay of every plant and preset and the S = 0 trade-off figure of the
corrected/text run on the analytic plant into docs/figures/.
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

FIGURES = {
    "figures/paper-s1_response.png": "paper-s1_response.png",
    "runs/paper-s1__analytic__paper-corrected__paper-text/figures/tradeoff.png": "paper-s1_tradeoff.png",
    "runs/paper-s1__analytic__paper-corrected__paper-text/figures/heave.png": "paper-s1_heave.png",
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("reproduction", nargs="?", default="runs/reproduce", type=Path)
    ap.add_argument("--dest", default=Path(__file__).resolve().parent.parent / "docs" / "figures", type=Path)
    args = ap.parse_args()
    args.dest.mkdir(parents=True, exist_ok=True)
    for src, name in FIGURES.items():
        shutil.copyfile(args.reproduction / src, args.dest / name)
        print(f"{args.reproduction / src} -> {args.dest / name}")


if __name__ == "__main__":
    main()

"""Write outputs under a temporary name and rename them when complete."""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from auv_mujoco.errors import ConfigError

#: A directory holding this file was written by the testbed and may be replaced.
MARKER = "config.json"


@contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """Yield a temporary sibling of ``path``; rename it onto ``path`` if the block succeeds."""
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_json(path: Path, data: Any) -> None:
    """Write JSON atomically (strict: NaN or infinity must have been replaced by null)."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2, allow_nan=False) + "\n")


def prepare_output_dir(out: Path, marker: str = MARKER) -> Path:
    """Check that ``out`` can be written and return a fresh temporary sibling directory.

    ``out`` must be new, empty, or a previous output of the testbed (it holds ``marker``).
    Raises :class:`ConfigError` otherwise or when the parent cannot be written.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"output path {out} exists and is not a directory")
    if out.is_dir() and any(out.iterdir()) and not (out / marker).exists():
        raise ConfigError(
            f"output directory {out} is not empty and was not written by auv-testbed; "
            "choose a new or empty directory"
        )
    parent = out.absolute().parent
    tmp = parent / f".{out.name}.tmp-{os.getpid()}"
    try:
        parent.mkdir(parents=True, exist_ok=True)
        if tmp.exists():
            shutil.rmtree(tmp)
        tmp.mkdir()
    except OSError as exc:
        raise ConfigError(f"cannot write output directory {out}: {exc.strerror or exc}") from None
    return tmp


def commit_output_dir(tmp: Path, out: Path) -> None:
    """Replace ``out`` by the completed temporary directory ``tmp``."""
    out = Path(out)
    if out.exists():
        trash = out.absolute().parent / f".{out.name}.old-{os.getpid()}"
        os.replace(out, trash)
        os.replace(tmp, out)
        shutil.rmtree(trash, ignore_errors=True)
    else:
        os.replace(tmp, out)


def discard_output_dir(tmp: Path) -> None:
    """Remove an incomplete temporary output directory."""
    shutil.rmtree(tmp, ignore_errors=True)

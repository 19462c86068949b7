"""Errors that the command line reports as one line on stderr with exit code 2."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any


class ConfigError(ValueError):
    """Bad user input: an unknown name, a malformed file, a non-physical value, a bad path.

    The message names what is wrong and where (file and field); the command line prints it
    on one line and exits with status 2, without a traceback.
    """


class UnrepresentableParams(ConfigError):  # noqa: N818 - the name runs record
    """A vehicle parameter set that a plant cannot represent (e.g. a negative inertia in MuJoCo).

    ``plant`` names the plant, ``reasons`` lists every violated condition. ``reproduce`` and
    campaigns record it per run and carry on; it is a :class:`ConfigError`, so a single run on
    the command line reports it on one line (catch it *before* ``ConfigError`` to tell them apart).
    """

    def __init__(self, plant: str, reasons: list[str]) -> None:
        self.plant = plant
        self.reasons = list(reasons)
        super().__init__(f"plant {plant} cannot represent this vehicle: " + "; ".join(reasons))


def read_toml(path: Path, what: str) -> dict[str, Any]:
    """Parse the TOML file ``path``; a missing, unreadable or malformed file is a ConfigError.

    ``what`` names the kind of file in the message (e.g. ``"scenario"``).
    """
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such {what} file") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: malformed TOML: {exc}") from None

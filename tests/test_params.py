"""Parameter sets: presets, provenance, TOML files and their errors."""

from __future__ import annotations

from dataclasses import asdict, fields
from pathlib import Path

import pytest

from auv_mujoco import params as P
from auv_mujoco.errors import ConfigError


def test_corrected_differs_from_printed_only_where_the_errata_say() -> None:
    printed, corrected = asdict(P.PAPER_PRINTED_VEHICLE), asdict(P.PAPER_CORRECTED_VEHICLE)
    changed = {k for k in printed if printed[k] != corrected[k]}
    assert changed == {"inertia_z_kgm2", "N_r", "X_uu", "Y_vv", "Y_vdot", "Z_wdot", "N_rdot",
                       "X_wdot", "Y_rdot"}
    assert corrected["X_wdot"] == printed["Z_udot"] and corrected["Y_rdot"] == printed["N_vdot"]


def test_observer_presets_differ_only_in_a_c() -> None:
    a, b = asdict(P.PAPER_PRINTED_OBSERVER), asdict(P.PAPER_CORRECTED_OBSERVER)
    assert {k for k in a if a[k] != b[k]} == {"a_c"}


@pytest.mark.parametrize("kind", [P.VehicleParams, P.HsmcGains, P.ObserverParams])
def test_every_field_has_unit_and_source(kind: type) -> None:
    for f in fields(kind):
        assert f.metadata["unit"] and f.metadata["source"], f.name


def test_toml_with_base_overrides_fields(tmp_path: Path) -> None:
    path = tmp_path / "v.toml"
    path.write_text('base = "paper-corrected"\nmass_kg = 20.0\n')
    v, src = P.resolve(P.VehicleParams, str(path))
    assert v.mass_kg == 20.0 and v.N_r == 12.32 and src == f"file:{path}"


def test_full_toml_roundtrip(tmp_path: Path) -> None:
    lines = [f"{k} = {v!r}" for k, v in asdict(P.PAPER_TABLE_GAINS).items()]
    path = tmp_path / "g.toml"
    path.write_text("\n".join(lines).replace("'", '"') + "\n")
    g, _ = P.resolve(P.HsmcGains, str(path))
    assert g == P.PAPER_TABLE_GAINS


def test_observer_toml_matrix(tmp_path: Path) -> None:
    path = tmp_path / "o.toml"
    path.write_text('base = "paper-printed"\na_c = [[-1.0, 0.0], [0.0, -2.0]]\n')
    o, _ = P.resolve(P.ObserverParams, str(path))
    assert o.a_c == ((-1.0, 0.0), (0.0, -2.0))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('base = "paper-corrected"\nmass_kg = nan\n', "mass_kg must be finite"),
        ('base = "paper-corrected"\nmass_kg = -1.0\n', "mass_kg must be positive"),
        ('base = "paper-corrected"\nmass = 3.0\n', "unknown vehicle parameter set field 'mass'"),
        ('base = "nope"\n', "unknown base preset 'nope'"),
        ("mass_kg = 3.0\n", "missing vehicle parameter set field"),
        ("mass_kg = = 3\n", "malformed TOML"),
        ('base = "paper-corrected"\nmass_kg = "heavy"\n', "mass_kg must be a number"),
    ],
)
def test_bad_vehicle_files_name_the_problem(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=message) as info:
        P.resolve(P.VehicleParams, str(path))
    assert str(path) in str(info.value)


def test_unknown_preset_name() -> None:
    with pytest.raises(ConfigError, match="unknown gain set 'fast'"):
        P.resolve(P.HsmcGains, "fast")


def test_gain_validation() -> None:
    with pytest.raises(ValueError, match="k1 must be positive"):
        P.HsmcGains(k1=0.0, k2=1.0, lam=1.0, beta=1.0, k=1.0, sigma=1.0, f2_form="eq24")
    with pytest.raises(ValueError, match="f2_form must be one of"):
        P.HsmcGains(k1=1.0, k2=1.0, lam=1.0, beta=1.0, k=1.0, sigma=1.0, f2_form="eq13")

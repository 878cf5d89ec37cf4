"""Every bad input is refused clearly (issue 8, item 1).

For every card kind (material, surface, lubricant, tribosystem, scenario, sweep), every surface
file type and every command (check, run, verify, friction-table, stribeck, sweep): unknown,
missing and wrongly typed keys, non-numbers, out-of-range and physically impossible values,
missing, unreadable or wrong-kind files, surfaces with NaN/inf or mismatched grids and bad
command-line options give exit status 2 and at most three lines on stderr (one preferred) that
name the file or option, the table and the key, never a traceback. ``formsim check`` runs the
physics-level loaders too (Vegter convexity, surface files, tribosystem references).

Most cases run ``formsim.cli.main`` in-process; a few real ``python -m formsim`` subprocesses
check the exit status and the absence of a traceback end to end. The hypothesis tests fuzz the
loaders with random TOML documents, mutated real cards, random ``--set`` overrides and random
surface files: the only exception allowed is a one-line ConfigError.

The cards are copies of models/ and scenarios/ with 32 x 32 pixel surfaces, so the physics
checks take milliseconds.
"""
from __future__ import annotations

import dataclasses
import datetime
import io
import json
import math
import re
import shutil
import subprocess
import sys
import tomllib
import typing
import warnings
import zipfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from formsim.cli import main as cli_main
from formsim.config import KINDS, ConfigError, describe, load_card, read_toml, schema_for
from formsim.config.material import MaterialCard

ROOT = Path(__file__).resolve().parents[1]
#: pixels a side of the surfaces in the copied cards (and of the ploughing grid)
SMALL = 32
#: the real cards, by kind (paths relative to the copied tree)
CARDS = {
    "material": "models/dc06.toml",
    "surface": "models/surfaces/dc06_edt.toml",
    "lubricant": "models/lubricants/n6130.toml",
    "tribosystem": "models/tribosystems/dc06_n6130.toml",
    "scenario": "scenarios/tophat.toml",
    "sweep": "scenarios/tophat_bhf_sweep.toml",
}
FUZZ = settings(deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                      HealthCheck.too_slow])


# ---------------------------------------------------------------- TOML writing (tests only)

_BARE = re.compile(r"[A-Za-z0-9_-]+")


def _key(k: str) -> str:
    return k if _BARE.fullmatch(k) else _string(k)


def _string(s: str) -> str:
    # JSON escapes every control character below U+0020; TOML also wants DEL escaped
    return json.dumps(s, ensure_ascii=False).replace("\x7f", "\\u007f")


def toml_value(v) -> str:
    """One TOML value (inline tables for dicts) of a bool, int, float, str, date, list or dict."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, (datetime.date, datetime.time)):
        return v.isoformat()
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"no TOML for {v!r}")


def dumps(doc: dict) -> str:
    """A TOML document (one ``key = value`` line per top-level key) that tomllib reads back."""
    text = "".join(f"{_key(k)} = {toml_value(v)}\n" for k, v in doc.items())
    tomllib.loads(text)  # the fuzz inputs must be valid TOML, or they test the wrong thing
    return text


# ---------------------------------------------------------------- the card tree and helpers

def _get(doc, path):
    for p in path:
        doc = doc[p]
    return doc


@pytest.fixture(scope="module")
def tree(tmp_path_factory) -> Path:
    """Copies of models/ and scenarios/ with SMALL x SMALL surfaces."""
    base = tmp_path_factory.mktemp("cards")
    shutil.copytree(ROOT / "models", base / "models")
    shutil.copytree(ROOT / "scenarios", base / "scenarios")
    for name in ("dc06_edt", "tool_ground"):
        path = base / "models" / "surfaces" / f"{name}.toml"
        doc = read_toml(path)
        doc["grid"].update(nx=SMALL, ny=SMALL)
        path.write_text(dumps(doc))
    for path in (base / "models" / "tribosystems").glob("*.toml"):
        doc = read_toml(path)
        doc["surfaces"]["ploughing_size_px"] = SMALL
        path.write_text(dumps(doc))
    scan = base / "models" / "surfaces" / "scan.npz"
    rng = np.random.default_rng(0)
    np.savez(scan, heights=rng.normal(0.0, 1e-3, (SMALL, SMALL)), pixel_size_mm=2.2e-3)
    return base


def variant(tree: Path, kind: str, edits, name: str) -> Path:
    """A copy of the real card of ``kind`` next to it (relative paths keep working), edited.

    edits: ``(op, dotted.key, value)`` with op "set", "del" or "rename" (value = new name).
    """
    src = tree / CARDS[kind]
    doc = read_toml(src)
    for op, dotted, value in edits:
        *parents, last = dotted.split(".")
        node = doc
        for p in parents:
            node = node.setdefault(p, {})
        if op == "set":
            node[last] = value
        elif op == "del":
            del node[last]
        else:
            node[value] = node.pop(last)
    out = src.with_name(f"x_{name}.toml")
    out.write_text(dumps(doc))
    return out


def run_cli(argv) -> int:
    try:
        return int(cli_main([str(a) for a in argv]))
    except SystemExit as exc:  # argparse errors
        return int(exc.code)


def refused(capsys, argv, *words) -> str:
    """Run ``formsim argv`` in-process: exit status 2, 1-3 lines on stderr, each word in them."""
    rc = run_cli(argv)
    err = capsys.readouterr().err
    assert rc == 2, f"exit status {rc}, stderr: {err!r}"
    lines = err.strip().splitlines()
    assert 1 <= len(lines) <= 3, err
    assert "Traceback" not in err and "error" in lines[-1], err
    for w in words:
        assert w in err, (w, err)
    return lines[-1]


def assert_one_line(exc: ConfigError) -> None:
    text = str(exc)
    assert text and "\n" not in text and "\r" not in text and text == exc.one_line()


# ---------------------------------------------------------------- cards: one test per error class

NAN, INF = float("nan"), float("inf")


def put(key, value):
    return ("set", key, value)


def drop(key):
    return ("del", key, None)


def rename(key, new_name):
    return ("rename", key, new_name)


CARD_CASES = [
    # material
    ("material", "typo", [put("elastic.E_Mpa", 2e5)], ["[elastic]", "E_Mpa", "unknown key"]),
    ("material", "renamed-table", [rename("hardening", "hardenning")], ["hardenning", "unknown key"]),
    ("material", "missing-key", [drop("elastic.E_MPa")], ["[elastic]", "E_MPa", "missing key"]),
    ("material", "missing-table", [drop("elastic")], ["elastic", "missing table"]),
    ("material", "missing-law-key", [drop("hardening.omega")], ["[hardening]", "omega", "missing key"]),
    ("material", "string-number", [put("elastic.nu", "0.3")], ["[elastic]", "nu", "expected a number"]),
    ("material", "list-for-number", [put("sheet.thickness_mm", [0.8])], ["thickness_mm", "expected a number"]),
    ("material", "number-for-list", [put("yield_locus.R", 1.85)], ["[yield_locus]", "R", "expected list"]),
    ("material", "table-for-number", [put("elastic.E_MPa", {"v": 1})], ["E_MPa", "expected a number"]),
    ("material", "bool-for-number", [put("elastic.E_MPa", True)], ["E_MPa", "expected a number"]),
    ("material", "nan", [put("elastic.E_MPa", NAN)], ["[elastic]", "E_MPa", "finite"]),
    ("material", "inf", [put("hardening.sigma_f0", INF)], ["[hardening]", "sigma_f0", "finite"]),
    ("material", "nan-in-list", [put("yield_locus.R", [1.8, NAN, 2.5])], ["R", "element 1", "finite"]),
    ("material", "negative-thickness", [put("sheet.thickness_mm", -0.8)],
     ["[sheet]", "thickness_mm", "out of range"]),
    ("material", "nu-0.5", [put("elastic.nu", 0.5)], ["nu", "out of range", "0.5)"]),
    ("material", "choice", [put("hardening.law", "johnson_cook")], ["[hardening]", "law", "choose one of"]),
    ("material", "list-length", [put("yield_locus.f_ps", [1.2, 1.2])], ["f_ps", "3 values"]),
    ("material", "f_un-normalisation", [put("yield_locus.f_un", [0.9, 0.99, 0.99])], ["f_un", "must be 1"]),
    ("material", "non-convex-locus", [put("yield_locus.f_sh", [0.9, 0.9, 0.9])], ["[yield_locus]", "f_sh", "convex"]),
    ("material", "plane-strain-refused", [put("yield_locus.f_ps", [2.5, 2.5, 2.5]),
                                           put("yield_locus.inconsistent_data", "refuse")],
     ["[yield_locus]", "f_ps", "convex"]),
    ("material", "wrong-kind", [put("kind", "materiel")], ["kind", "not a card kind"]),
    ("material", "kind-not-string", [put("kind", ["material"])], ["kind", "expected a string"]),
    ("material", "no-kind", [drop("kind")], ["kind: missing", "a card starts with kind = one of"]),
    ("material", "date-for-string", [put("name", datetime.date(2013, 1, 1))], ["name", "expected a string"]),
    # surface
    ("surface", "typo", [put("synthesis.Sq_mu", 1.9)], ["[synthesis]", "Sq_mu", "unknown key"]),
    ("surface", "missing-key", [drop("synthesis.Sq_um")], ["[synthesis]", "Sq_um", "missing key"]),
    ("surface", "missing-table", [drop("surface")], ["surface", "missing table"]),
    ("surface", "float-for-int", [put("grid.nx", 32.5)], ["[grid]", "nx", "expected an integer"]),
    ("surface", "string-for-int", [put("grid.ny", "32")], ["[grid]", "ny", "expected an integer"]),
    ("surface", "nan", [put("synthesis.Sq_um", NAN)], ["[synthesis]", "Sq_um", "finite"]),
    ("surface", "inf", [put("synthesis.correlation_length_x_um", INF)], ["correlation_length_x_um", "finite"]),
    ("surface", "negative-Sq", [put("synthesis.Sq_um", -1.9)], ["[synthesis]", "Sq_um", "out of range"]),
    ("surface", "zero-pixel", [put("grid.pixel_size_um", 0.0)], ["[grid]", "pixel_size_um", "out of range"]),
    ("surface", "impossible-kurtosis", [put("synthesis.skewness", 2.0), put("synthesis.kurtosis", 4.0)],
     ["[synthesis]", "kurtosis", "impossible"]),
    ("surface", "choice", [put("synthesis.acf", "lorentzian")], ["acf", "choose one of"]),
    ("surface", "both-tables", [put("measured", {"file": "scan.npz"})], ["synthesis", "exactly one"]),
    ("surface", "no-grid", [drop("grid")], ["grid", "needs a [grid]"]),
    ("surface", "missing-file", [drop("synthesis"), put("measured", {"file": "nope.npz"})],
     ["[measured]", "file", "file not found"]),
    ("surface", "folder-for-file", [drop("synthesis"), put("measured", {"file": "."})],
     ["[measured]", "file", "not a file"]),
    ("surface", "garbage-file", [drop("synthesis"), put("measured", {"file": "garbage.npy"})],
     ["garbage.npy", "cannot read"]),
    ("surface", "nan-file", [drop("synthesis"), put("measured", {"file": "nan.npz"})],
     ["nan.npz", "NaN"]),
    ("surface", "mismatched-coordinates", [drop("synthesis"), put("measured", {"file": "coords.npz"})],
     ["coords.npz", "x_mm", "do not match"]),
    ("surface", "grid-larger-than-scan", [drop("synthesis"), put("measured", {"file": "scan.npz"}),
                                          put("grid.nx", 4 * SMALL)], ["[grid]", "scan.npz"]),
    # lubricant
    ("lubricant", "typo", [put("lubricant.viscosity_mpa_s", 23.0)],
     ["[lubricant]", "viscosity_mpa_s", "unknown key"]),
    ("lubricant", "missing-key", [drop("lubricant.viscosity_mPa_s")], ["viscosity_mPa_s", "missing key"]),
    ("lubricant", "missing-table", [drop("lubricant")], ["lubricant", "missing table"]),
    ("lubricant", "string-number", [put("lubricant.viscosity_mPa_s", "23")],
     ["viscosity_mPa_s", "expected a number"]),
    ("lubricant", "nan", [put("lubricant.viscosity_mPa_s", NAN)], ["viscosity_mPa_s", "finite"]),
    ("lubricant", "inf", [put("lubricant.density_g_cm3", -INF)], ["density_g_cm3", "finite"]),
    ("lubricant", "negative-viscosity", [put("lubricant.viscosity_mPa_s", -23.0)],
     ["viscosity_mPa_s", "out of range"]),
    ("lubricant", "zero-viscosity", [put("lubricant.viscosity_mPa_s", 0.0)], ["viscosity_mPa_s", "out of range"]),
    # tribosystem
    ("tribosystem", "typo", [put("model.persistance_eta", 0.5)], ["[model]", "persistance_eta", "unknown key"]),
    ("tribosystem", "missing-key", [drop("surfaces.tool")], ["[surfaces]", "tool", "missing key"]),
    ("tribosystem", "missing-table", [drop("material")], ["material", "missing table"]),
    ("tribosystem", "float-for-int", [put("model.junction_max_iter", 2.5)], ["junction_max_iter", "integer"]),
    ("tribosystem", "nan", [put("boundary_layer.C_Pa", NAN)], ["[boundary_layer]", "C_Pa", "finite"]),
    ("tribosystem", "negative-C", [put("boundary_layer.C_Pa", -0.38)], ["[boundary_layer]", "C_Pa", "out of range"]),
    ("tribosystem", "negative-B", [put("model.hardness_factor_B", -2.8)], ["hardness_factor_B", "out of range"]),
    ("tribosystem", "choice", [put("model.n_s", 3.0)], ["[model]", "n_s", "choose one of"]),
    ("tribosystem", "no-asperities", [put("model.asperity_density.a1_1_mm", 0.0),
                                      put("model.asperity_density.a2_1_mm", 0.0)],
     ["[model.asperity_density]", "a1_1_mm", "positive"]),
    ("tribosystem", "missing-card", [put("material.card", "../dc07.toml")], ["[material]", "card", "file not found"]),
    ("tribosystem", "card-of-wrong-kind", [put("lubricant.card", "../dc06.toml")],
     ["dc06.toml", "kind", "lubricant"]),
    ("tribosystem", "folder-for-card", [put("surfaces.sheet", "../surfaces")], ["[surfaces]", "sheet", "not a file"]),
    ("tribosystem", "garbage-card", [put("surfaces.sheet", "../surfaces/garbage.toml")],
     ["garbage.toml", "cannot read"]),
    ("tribosystem", "nan-surface-file", [put("surfaces.tool", "../surfaces/nan.npz")], ["nan.npz", "NaN"]),
    ("tribosystem", "bad-override-syntax", [put("material.overrides", ["sheet.thickness_mm"])],
     ["[material]", "overrides", "key=value"]),
    ("tribosystem", "bad-override-value", [put("material.overrides", ["sheet.thickness_mm=-1"])],
     ["dc06.toml", "thickness_mm", "out of range"]),
    ("tribosystem", "bad-surface-override", [put("surfaces.tool_overrides", ["grid.nxx=3"])],
     ["tool_ground_calibrated.toml", "nxx", "unknown key"]),
    # scenario
    ("scenario", "typo", [put("process.blankholder_force_KN", 10.0)],
     ["[process]", "blankholder_force_KN", "unknown key"]),
    ("scenario", "missing-key", [drop("sheet.material")], ["[sheet]", "material", "missing key"]),
    ("scenario", "missing-table", [drop("sheet")], ["sheet", "missing table"]),
    ("scenario", "string-number", [put("process.stroke_mm", "75")], ["[process]", "stroke_mm", "expected a number"]),
    ("scenario", "nan", [put("process.punch_speed_mm_s", NAN)], ["punch_speed_mm_s", "finite"]),
    ("scenario", "inf", [put("process.blankholder_force_kN", INF)], ["blankholder_force_kN", "finite"]),
    ("scenario", "negative-thickness", [put("sheet.thickness_mm", -0.8)],
     ["[sheet]", "thickness_mm", "out of range"]),
    ("scenario", "negative-radius", [put("geometry.die_radius_mm", -4.0)], ["[geometry]", "die_radius_mm", "out of range"]),
    ("scenario", "negative-threads", [put("numerics.threads", -1)], ["[numerics]", "threads", "out of range"]),
    ("scenario", "more-threads-than-numba-has", [put("numerics.threads", 4096)],
     ["[numerics]", "threads", "NUMBA_NUM_THREADS"]),
    ("scenario", "unknown-problem", [put("problem", "cross die")], ["problem", "choose one of", "top-hat strip"]),
    ("scenario", "geometry-key-of-another-problem", [put("geometry.corner_radius_mm", 10.0)],
     ["[geometry]", "corner_radius_mm", "unknown key"]),
    ("scenario", "unknown-tool", [put("tools.binder.control", "force")], ["tools", "binder", "no tool", "punch"]),
    ("scenario", "tool-control-not-allowed", [put("tools.punch.control", "force")],
     ["tools", "punch", "control", "displacement"]),
    ("scenario", "tool-control-unknown", [put("tools.die.control", "glued")], ["[tools.die]", "control", "choose one of"]),
    ("scenario", "tool-key-typo", [put("tools.die.muu", 0.1)], ["[tools.die]", "muu", "unknown key"]),
    ("scenario", "tool-mu-out-of-range", [put("tools.die.mu", 3.0)], ["[tools.die]", "mu", "out of range"]),
    ("scenario", "tool-tribosystem-missing", [put("tools.die.tribosystem", "../models/none.toml")],
     ["[tools.die]", "tribosystem", "file not found"]),
    ("scenario", "negative-mu", [put("friction.mu", -0.1)], ["[friction]", "mu", "out of range"]),
    ("scenario", "choice", [put("friction.model", "magic")], ["[friction]", "model", "choose one of"]),
    ("scenario", "punch-radius-intersects", [put("geometry.punch_radius_mm", 25.0)],
     ["punch_radius_mm", "half the punch"]),
    ("scenario", "clearance-intersects-sheet", [put("geometry.clearance_mm", 0.5)], ["clearance_mm", "intersect"]),
    ("scenario", "die-intersects-itself", [put("geometry.die_radius_mm", 47.5)], ["die_radius_mm", "intersects itself"]),
    ("scenario", "ramp-beyond-stroke", [put("process.ramp_mm", 80.0)], ["ramp_mm", "stroke_mm"]),
    ("scenario", "mixed-without-tribosystem", [put("friction.model", "mixed"), drop("friction.tribosystem")],
     ["[friction] tribosystem", "needs"]),
    ("scenario", "missing-card", [put("sheet.material", "../models/dc07.toml")],
     ["[sheet]", "material", "file not found"]),
    ("scenario", "folder-for-card", [put("sheet.material", "../models")], ["[sheet]", "material", "not a file"]),
    ("scenario", "material-of-wrong-kind", [put("sheet.material", "../models/lubricants/n6130.toml")],
     ["n6130.toml", "kind", "material"]),
    ("scenario", "lubricant-of-wrong-kind", [put("lubricant.card", "../models/dc06.toml")],
     ["dc06.toml", "kind", "lubricant"]),
    ("scenario", "tribosystem-of-wrong-kind", [put("friction.tribosystem", "../models/dc06.toml")],
     ["dc06.toml", "kind", "tribosystem"]),
    ("scenario", "non-convex-material", [put("sheet.material", "../models/x_non-convex-locus.toml")],
     ["x_non-convex-locus.toml", "f_sh", "convex"]),
    # sweep
    ("sweep", "typo", [put("sweep.scenarion", "tophat.toml")], ["[sweep]", "scenarion", "unknown key"]),
    ("sweep", "missing-key", [drop("sweep.scenario")], ["[sweep]", "scenario", "missing key"]),
    ("sweep", "missing-table", [drop("sweep")], ["sweep", "missing table"]),
    ("sweep", "swept-typo", [rename("grid.process.blankholder_force_kN", "blankholder_force_KN"),
                             put("plot.x", "process.blankholder_force_KN")],
     ["variant", "tophat.toml", "[process]", "blankholder_force_KN", "unknown key"]),
    ("sweep", "swept-string", [put("grid.process.blankholder_force_kN", ["ten"])],
     ["variant", "blankholder_force_kN", "expected a number"]),
    ("sweep", "swept-nan", [put("grid.process.blankholder_force_kN", [10.0, NAN])],
     ["variant", "blankholder_force_kN", "finite"]),
    ("sweep", "swept-out-of-range", [put("grid.process.blankholder_force_kN", [10.0, -17.5])],
     ["variant", "blankholder_force_kN", "out of range"]),
    ("sweep", "nested-list", [put("grid.process.blankholder_force_kN", [[10.0]])],
     ["[grid.process] blankholder_force_kN", "list elements"]),
    ("sweep", "empty-list", [put("grid.process.blankholder_force_kN", [])], ["blankholder_force_kN", "empty list"]),
    ("sweep", "label-type", [put("sets", [{"label": 3, "friction": {"mu": 0.1}}])], ["sets[0].label", "string"]),
    ("sweep", "duplicate-variant", [put("sets", [{"friction": {"mu": 0.1}}, {"friction": {"mu": 0.1}}]),
                                   put("plot.group", [])],
     ["sets", "twice"]),
    ("sweep", "bad-override-syntax", [put("sweep.overrides", ["process.stroke_mm"])],
     ["[sweep]", "overrides", "key=value"]),
    ("sweep", "plot-not-swept", [put("plot.x", "process.stroke_mm")], ["[plot] x", "not a swept key"]),
    ("sweep", "missing-scenario", [put("sweep.scenario", "tophat2.toml")], ["[sweep]", "scenario", "file not found"]),
    ("sweep", "scenario-of-wrong-kind", [put("sweep.scenario", "../models/dc06.toml")],
     ["dc06.toml", "kind", "scenario"]),
]


@pytest.fixture(scope="module")
def bad_files(tree):
    """Broken surface files and cards next to the copied surface cards."""
    folder = tree / "models" / "surfaces"
    (folder / "garbage.npy").write_bytes(bytes(range(256)) * 4)
    (folder / "garbage.toml").write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff\xfe" * 20)
    heights = np.zeros((SMALL, SMALL))
    heights[3, 4] = np.nan
    np.savez(folder / "nan.npz", heights=heights, pixel_size_mm=2.2e-3)
    np.savez(folder / "coords.npz", heights=np.zeros((SMALL, SMALL)), pixel_size_mm=2.2e-3,
             x_mm=np.arange(SMALL - 1) * 2.2e-3)
    return folder


@pytest.mark.parametrize("kind, name, edits, words", CARD_CASES, ids=[f"{c[0]}-{c[1]}" for c in CARD_CASES])
def test_bad_card_is_refused_in_one_line_naming_the_key(tree, bad_files, capsys, kind, name, edits, words):
    if name == "non-convex-material":
        variant(tree, "material", [put("yield_locus.f_sh", [0.9, 0.9, 0.9])], "non-convex-locus")
    card = variant(tree, kind, edits, name)
    line = refused(capsys, ["check", card], *words)
    assert line.startswith("formsim: error: ")


def test_the_real_cards_pass_check_and_the_summary_skips_unset_keys(tree, capsys):
    for kind, rel in CARDS.items():
        assert run_cli(["check", tree / rel]) == 0, capsys.readouterr().err
        out = capsys.readouterr().out
        assert f"valid {kind} card" in out and "None" not in out
    assert run_cli(["check", tree / CARDS["material"]]) == 0
    out = capsys.readouterr().out
    assert "sigma_f0 = 101.47 MPa" in out and "convex" in out
    assert not re.search(r"^\s*(K|sigma_0|Q|b|sigma_y) = ", out, flags=re.M)  # other laws' keys
    card = load_card(tree / CARDS["material"], MaterialCard, ["hardening.law=\"swift\"", "hardening.K=500.0"])
    lines = describe(card)
    assert "    K = 500.0 MPa" in [f"  {line}" for line in lines] and not any("None" in x for x in lines)


def test_one_error_format_file_table_key_message(tree, capsys):
    """Every error reads ``FILE: [table] key: message`` (a top-level key: ``FILE: key:``; a
    whole table: ``FILE: [table]: ``; an option in the place of FILE)."""
    cases = [
        ("scenario", [put("process.blankholder_force_KN", 10.0)], "typo", "[process] blankholder_force_KN: unknown key"),
        ("scenario", [put("geometry.punch_radius_mm", 25.0)], "radius", "[geometry] punch_radius_mm: "),
        ("scenario", [drop("sheet")], "table", "[sheet]: missing table"),
        ("material", [put("kind", "materiel")], "kind", "kind: 'materiel' is not a card kind"),
        ("sweep", [put("grid.process.blankholder_force_kN", [[10.0]])], "nested",
         "[grid.process] blankholder_force_kN: list elements"),
    ]
    for kind, edits, name, expected in cases:
        card = variant(tree, kind, edits, f"format-{name}")
        line = refused(capsys, ["check", card])
        assert line.startswith(f"formsim: error: {card}: {expected}"), line
    line = refused(capsys, ["check", tree / CARDS["material"], "--set", "nokey"])
    assert line.startswith("formsim: error: --set: nokey: expected key=value"), line


def test_set_errors_name_the_override(tree, capsys):
    """A bad value that came from --set is blamed on the override, not only on the card."""
    scenario = tree / CARDS["scenario"]
    line = refused(capsys, ["check", scenario, "--set", "process.stroke_mm=-5"])
    assert line == (f"formsim: error: {scenario}: [process] stroke_mm: -5.0 is out of range, allowed "
                    "(0.0, 1000.0] mm (override process.stroke_mm=-5)"), line
    line = refused(capsys, ["check", scenario, "--set", "proces.stroke_mm=70"])
    assert line.endswith("(override proces.stroke_mm=70)") and ": proces: unknown key" in line, line
    line = refused(capsys, ["run", scenario, "--out", tree / "r", "--set", "process.stroke_mm=abc"])
    assert "[process] stroke_mm: expected a number, got 'abc'" in line and "(override process.stroke_mm=abc)" in line
    # the same bad value in the card itself names no override
    card = variant(tree, "scenario", [put("process.stroke_mm", -5.0)], "stroke")
    assert "override" not in refused(capsys, ["check", card, "--set", "process.ramp_mm=2"])


def test_check_lists_the_defaults_it_applied(tree, capsys):
    """A key left out of a card takes its documented default, and check says so (with units)."""
    full = tree / CARDS["scenario"]
    assert run_cli(["check", full]) == 0
    out = capsys.readouterr().out
    assert "  defaults applied (keys not in the card):" in out
    assert "process.stroke_mm" not in out.split("defaults applied")[1]
    short = variant(tree, "scenario", [drop("process.stroke_mm"), drop("numerics")], "defaults")
    assert run_cli(["check", short]) == 0
    applied = capsys.readouterr().out.split("defaults applied (keys not in the card):")[1].splitlines()
    assert "    process.stroke_mm = 75.0 mm" in applied
    assert "    numerics.speed_scale = 200.0" in applied and "    numerics.closing_steps = 3000" in applied
    assert not any("clearance_mm" in line for line in applied)  # unset optional key: no default value
    # given by --set: not a default
    assert run_cli(["check", short, "--set", "process.stroke_mm=60"]) == 0
    assert "process.stroke_mm" not in capsys.readouterr().out.split("defaults applied")[1]


def test_check_prints_surface_statistics_with_units(tree, capsys):
    """Heights in um (the unit of the cards), shape parameters without unit, densities per mm^2."""
    from formsim.surface import load_surface, statistics

    card = tree / "models" / "surfaces" / "dc06_edt.toml"
    assert run_cli(["check", card]) == 0
    out = capsys.readouterr().out
    stats = statistics(load_surface(card))
    assert f"  Sq = {stats['Sq'] * 1e3:.4g} um" in out and f"  Sz = {stats['Sz'] * 1e3:.4g} um" in out
    assert f"  Ssk = {stats['Ssk']:.4g}\n" in out
    assert f"  summit density = {stats['summit_density_1_mm2']:.4g} 1/mm^2" in out
    assert 1.0 < stats["Sq"] * 1e3 < 3.0  # the card's 1.9 um, on the small test grid


@pytest.mark.parametrize("name, content, words", [
    ("missing.toml", None, ["missing.toml", "file not found"]),
    ("folder.toml", "dir", ["folder.toml", "cannot read"]),
    ("binary.toml", b"\x00\x01\xff\xfe\x80garbage", ["binary.toml", "cannot read"]),
    ("latin1.toml", 'kind = "material"\nname = "Stahl \xe4"\n'.encode("latin-1"), ["latin1.toml", "cannot read"]),
    ("broken.toml", b'kind = "material"\n[elastic\nE_MPa = 1\n', ["broken.toml", "not valid TOML"]),
    ("empty.toml", b"", ["empty.toml: empty file", 'a card starts with kind = one of "material"']),
    ("comments.toml", b"# nothing yet\n", ["comments.toml: empty file"]),
    ("table-kind.toml", b"[kind]\na = 1\n", ["table-kind.toml", "kind", "expected a string"]),
])
def test_missing_unreadable_and_garbage_card_files(tmp_path, capsys, name, content, words):
    path = tmp_path / name
    if content == "dir":
        path.mkdir()
    elif content is not None:
        path.write_bytes(content)
    refused(capsys, ["check", path], *words)


# ---------------------------------------------------------------- surface files

def _npz(path, **arrays):
    np.savez(path, **arrays)


@pytest.mark.parametrize("name, make, words", [
    ("nan.npy", lambda p: np.save(p, np.array([[0.0, np.nan], [1.0, 2.0]])), ["nan.npy", "NaN"]),
    ("inf.txt", lambda p: p.write_text("# pixel_size_mm = 0.001\n1 2 inf\n3 4 5\n"), ["inf.txt", "NaN or infinite"]),
    ("ragged.txt", lambda p: p.write_text("# pixel_size_mm = 0.001\n1 2 3\n4 5\n"),
     ["ragged.txt", "line 3", "equal length"]),
    ("words.csv", lambda p: p.write_text("1,2,3\n4,five,6\n"), ["words.csv", "line 2", "not a number"]),
    ("empty.txt", lambda p: p.write_text("# pixel_size_mm = 0.001\n"), ["empty.txt", "no height data"]),
    ("unit.asc", lambda p: p.write_text("# unit = furlong\n# pixel_size_mm = 0.001\n1 2\n3 4\n"),
     ["unit.asc", "furlong"]),
    ("pixel.txt", lambda p: p.write_text("# pixel_size_mm = -2\n1 2\n3 4\n"), ["pixel.txt", "pixel_size_mm"]),
    ("cube.npy", lambda p: np.save(p, np.zeros((2, 3, 4))), ["cube.npy", "2D grid"]),
    ("point.npy", lambda p: np.save(p, np.float64(1.0)), ["point.npy", "2D grid"]),
    ("text.npy", lambda p: np.save(p, np.array([["a", "b"], ["c", "d"]])), ["text.npy", "real numbers"]),
    ("complex.npz", lambda p: _npz(p, heights=np.ones((3, 3)) * 1j, pixel_size_mm=1e-3),
     ["complex.npz", "real numbers"]),
    ("noheights.npz", lambda p: _npz(p, z=np.ones((3, 3))), ["noheights.npz", "heights", "missing array"]),
    ("coords.npz", lambda p: _npz(p, heights=np.ones((3, 4)), x_mm=np.arange(3) * 1e-3),
     ["coords.npz", "x_mm", "do not match"]),
    ("uneven.npz", lambda p: _npz(p, heights=np.ones((3, 4)), x_mm=np.array([0.0, 1.0, 3.0, 4.0]) * 1e-3),
     ["uneven.npz", "x_mm", "uniformly"]),
    ("spacing.npz", lambda p: _npz(p, heights=np.ones((3, 4)), pixel_size_mm=2e-3, x_mm=np.arange(4) * 1e-3),
     ["spacing.npz", "x_mm", "differs"]),
    ("garbage.npz", lambda p: p.write_bytes(b"PK\x03\x04" + bytes(200)), ["garbage.npz", "cannot read"]),
    ("garbage.npy", lambda p: p.write_bytes(bytes(range(256))), ["garbage.npy", "cannot read"]),
    ("latin1.txt", lambda p: p.write_bytes("# Höhe\n1 2\n3 4\n".encode("latin-1")), ["latin1.txt", "cannot read"]),
    ("folder.npy", lambda p: p.mkdir(), ["folder.npy", "not found"]),
    ("missing.npz", lambda p: None, ["missing.npz", "not found"]),
])
def test_bad_surface_files(tmp_path, capsys, name, make, words):
    path = tmp_path / name
    make(path)
    refused(capsys, ["check", path], *words)


# ---------------------------------------------------------------- command-line options

def test_command_line_options(tree, tmp_path, capsys):
    tribo = tree / CARDS["tribosystem"]
    scenario = tree / CARDS["scenario"]
    sweep = tree / CARDS["sweep"]
    material = tree / CARDS["material"]
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    ft = ["friction-table", tribo, "--out", tmp_path / "t.npz"]
    cases = [
        # friction-table: grids, workers, formats, outputs, overrides (all before any work)
        (ft + ["--pressures", "a,b"], ["--pressures", "comma-separated numbers"]),
        (ft + ["--pressures", "1,nan"], ["--pressures", "finite"]),
        (ft + ["--pressures", "1,inf"], ["--pressures", "finite"]),
        (ft + ["--pressures=-1,2"], ["--pressures", "non-negative"]),
        (ft + ["--pressures", "5,2,10"], ["--pressures", "increase"]),
        (ft + ["--pressures", "2,2"], ["--pressures", "increase"]),
        (ft + ["--pressures", ","], ["--pressures"]),
        (ft + ["--strains", "0,0.1,50"], ["--strains", "at most 2"]),
        (ft + ["--workers", "0"], ["--workers", "at least 1"]),
        (ft + ["--workers", "two"], ["--workers", "invalid int"]),
        (ft + ["--format", "xls"], ["--format", "invalid choice"]),
        (["friction-table", tribo, "--out", tmp_path], ["--out", "is a folder"]),
        (["friction-table", tribo, "--out", a_file / "t.npz"], ["--out", "a_file", "not a folder"]),
        (ft + ["--plot", tmp_path], ["--plot", "is a folder"]),
        (ft + ["--set", "model.n_s"], ["--set", "model.n_s", "key=value"]),
        (ft + ["--set", "model.n_s=3"], ["[model]", "n_s", "choose one of"]),
        (ft + ["--set", "model.persistance_eta=0.5"], ["[model]", "persistance_eta", "unknown key"]),
        (["friction-table", material, "--out", tmp_path / "t.npz"], ["dc06.toml", "kind", "tribosystem"]),
        (["friction-table", tribo], ["--out", "required"]),
        # stribeck: the test-case settings, the output folder, the card's overrides
        (["stribeck", tribo, "--out", tmp_path / "s", "--set", "stribeck.length_mm=-1"],
         ["[stribeck]", "length_mm", "out of range"]),
        (["stribeck", tribo, "--out", tmp_path / "s", "--set", "stribeck.lenght_mm=1"],
         ["[stribeck]", "lenght_mm", "unknown key"]),
        (["stribeck", tribo, "--out", tmp_path / "s", "--set", "stribeck.p_in_MPa=nan"], ["p_in_MPa", "finite"]),
        (["stribeck", tribo, "--out", tmp_path / "s", "--set", "stribeck.speed_max_mm_s=0.5"],
         ["speed_max_mm_s", "speed_min_mm_s"]),
        (["stribeck", tribo, "--out", tmp_path / "s", "--set", "stribeck.n_speeds=2.5"], ["n_speeds", "integer"]),
        (["stribeck", tribo, "--out", a_file, "--set", "stribeck.n_speeds=2"], ["--out", "is a file"]),
        (["stribeck", tribo, "--out", tmp_path / "s", "--set", "stribeck.profile_speeds_mm_s=[]"],
         ["[stribeck]", "profile_speeds_mm_s", "empty list"]),
        (["stribeck", tribo, "--out", tmp_path / "s", "--set", "stribeck.lengths_mm=[5, -1]"],
         ["[stribeck]", "lengths_mm", "element 1", "out of range"]),
        (["stribeck", tribo, "--out", tmp_path / "s", "--set", "boundary_layer.C_Pa=-1"], ["C_Pa", "out of range"]),
        # sweep
        (["sweep", sweep, "--out", tmp_path / "w", "--workers", "0"], ["--workers", ">= 1"]),
        (["sweep", sweep, "--out", tmp_path / "w", "--workers", "x"], ["--workers", "whole number"]),
        (["sweep", sweep, "--out", tmp_path / "w", "--workers", "2", "--scheduler", "tcp://x:1"],
         ["--scheduler", "not allowed with"]),
        (["sweep", sweep, "--out", tmp_path / "w", "--set", "process.blankholder_force_kN=5"],
         ["blankholder_force_kN", "swept by this card"]),
        (["sweep", sweep, "--out", tmp_path / "w", "--set", "process.stroke_mm=-3"], ["stroke_mm", "out of range"]),
        (["sweep", sweep, "--out", tmp_path / "w", "--set", "=3"], ["--set", "table.key=value"]),
        (["sweep", tmp_path / "nope.toml", "--out", tmp_path / "w"], ["nope.toml", "not found"]),
        (["sweep", sweep, "--out", a_file], ["--out", "is a file"]),
        # run
        (["run", scenario, "--out", tmp_path / "r", "--max-steps", "0"], ["--max-steps", "positive"]),
        (["run", scenario, "--out", tmp_path / "r", "--max-steps", "ten"], ["--max-steps", "invalid int"]),
        (["run", scenario, "--out", tmp_path / "r", "--friction", "magic"], ["--friction", "invalid choice"]),
        (["run", scenario, "--out", tmp_path / "r", "--set", "process"], ["--set", "key=value"]),
        (["run", scenario, "--out", tmp_path / "r", "--set", "process.stroke_mm=abc"],
         ["[process]", "stroke_mm", "number"]),
        (["run", scenario, "--out", tmp_path / "r", "--set", "proces.stroke_mm=70"], ["proces", "unknown key"]),
        (["run", tmp_path / "nope.toml", "--out", tmp_path / "r"], ["nope.toml", "not found"]),
        (["run", scenario], ["--out", "required"]),
        (["run", scenario, "--out", a_file, "--max-steps", "1"], ["--out", "is a file"]),
        (["run", scenario, "--out", tmp_path / "r", "--set", "process.punch_speed_mm_s=5e-324"],
         ["punch_speed_mm_s", "out of range"]),
        # check
        (["check", material, "--set", "nokey"], ["--set", "nokey", "key=value"]),
        (["check", material, "--set", "elastic..E_MPa=1"], ["--set", "table.key=value"]),
        (["check", material, "--set", "elastic=3"], ["elastic", "expected a table"]),
        (["check", material, "--set", "name.first=3"], ["name", "is a value, not a table"]),
        (["check", material, "--set", "elastic.E_MPa=nan"], ["[elastic]", "E_MPa", "finite"]),
        (["check", material, "--set", "kind=\"surface\""], ["kind", "surface"]),
        (["check"], ["FILE", "required"]),
        (["check", tree / "models" / "surfaces" / "scan.npz", "--set", "grid.nx=3"], ["--set", "surface file"]),
        # verify and the command itself
        (["verify", "--bogus"], ["unrecognized arguments", "--bogus"]),
        (["bogus"], ["invalid choice", "bogus"]),
        ([], ["required"]),
    ]
    for argv, words in cases:
        refused(capsys, argv, *words)


def test_unreachable_dask_scheduler_is_one_line(tree, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("formsim.cluster.CONNECT_TIMEOUT_S", 0.5)
    refused(capsys, ["friction-table", tree / CARDS["tribosystem"], "--out", tmp_path / "t.npz",
                     "--pressures", "1,2", "--strains", "0", "--quiet", "--scheduler", "tcp://127.0.0.1:9"],
            "--scheduler", "tcp://127.0.0.1:9", "cannot connect")
    assert not (tmp_path / "t.npz").exists()


# ---------------------------------------------------------------- end to end: real processes

def test_real_processes_exit_2_with_one_line_and_no_traceback(tree, tmp_path):
    """A handful of `python -m formsim` runs: exit status 2, one line on stderr, no traceback."""
    bad_material = variant(tree, "material", [put("yield_locus.f_sh", [0.9, 0.9, 0.9])], "e2e")
    tribo = tree / CARDS["tribosystem"]
    cases = [
        (["check", bad_material], ["x_e2e.toml", "[yield_locus]", "f_sh"]),
        (["run", tmp_path / "missing.toml", "--out", tmp_path / "r"], ["missing.toml", "not found"]),
        (["friction-table", tribo, "--out", tmp_path / "t.npz", "--pressures", "a,b"], ["--pressures"]),
        (["sweep", tree / CARDS["sweep"], "--out", tmp_path / "w", "--workers", "0"], ["--workers"]),
        (["stribeck", tribo, "--out", tmp_path / "s", "--set", "stribeck.n_speeds=-1"], ["n_speeds"]),
        (["verify", "--only"], ["--only", "expected one argument"]),
    ]
    for argv, words in cases:
        proc = subprocess.run([sys.executable, "-m", "formsim", *map(str, argv)], cwd=tmp_path,
                              capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2, (argv, proc.stderr)
        assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
        for w in words:
            assert w in proc.stderr, (w, proc.stderr)
        assert proc.stdout == ""


# ---------------------------------------------------------------- hypothesis: the loaders never crash

SCALARS = st.one_of(
    st.booleans(), st.integers(min_value=-2 ** 63, max_value=2 ** 63 - 1),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.sampled_from([0, 1, -1, 0.0, -0.0, 1e-300, 1e300, "", "nan", "../dc06.toml", "."]),
    st.dates(), st.datetimes(timezones=st.none()).map(lambda d: d.replace(microsecond=0)),
)
VALUES = st.recursive(SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=8), inner, max_size=4)), max_leaves=12)


def _schema_doc(cls, depth: int = 0):
    """Documents shaped like schema ``cls``: any subset of its keys (plus a stranger), each
    with a plausible value of its type, a random value, or a nested document."""
    hints = typing.get_type_hints(cls)
    fields = [f for f in dataclasses.fields(cls) if f.init]

    def value_for(f):
        tp = hints[f.name]
        args = [a for a in typing.get_args(tp) if a is not type(None)] or [tp]
        options = [VALUES]
        for a in args:
            if dataclasses.is_dataclass(a) and depth < 3:
                options.append(_schema_doc(a, depth + 1))
            elif a is float:
                lo, hi = f.metadata.get("lo"), f.metadata.get("hi")
                options.append(st.floats(min_value=lo if lo is not None else -1e6,
                                         max_value=hi if hi is not None else 1e6))
            elif a is int:
                options.append(st.integers(min_value=-5, max_value=5000))
            elif typing.get_origin(a) is tuple:
                options.append(st.lists(st.floats(min_value=-1.0, max_value=5.0), max_size=4))
            # TOML has no null: a choice None is written by leaving the key out (optional keys)
            choices = [c for c in f.metadata.get("choices") or () if c is not None]
            if choices:
                options.append(st.sampled_from(choices))
        return st.one_of(options)

    return st.fixed_dictionaries({}, optional={
        **{f.name: value_for(f) for f in fields}, "unknown_key": VALUES})


def _check_file(path: Path, capsys) -> None:
    """`formsim check path`: 0, or 2 with one error line; any other exception fails the test."""
    rc = run_cli(["check", path])
    err = capsys.readouterr().err
    assert rc in (0, 2), err
    if rc == 2:
        lines = err.strip().splitlines()
        assert lines and lines[-1].startswith("formsim: error: ") and len(lines) <= 3, err


@settings(FUZZ, max_examples=150)
@given(data=st.data())
def test_fuzz_random_documents_shaped_like_each_schema(tree, capsys, data):
    """Random documents with the keys of a schema (and strangers) through `formsim check`."""
    kind = data.draw(st.sampled_from(sorted(KINDS)))
    doc = data.draw(_schema_doc(schema_for(kind)))
    doc["kind"] = data.draw(st.one_of(st.just(kind), VALUES), label="kind")
    path = tree / "models" / "surfaces" / "fuzz_doc.toml"  # relative paths resolve among real cards
    path.write_text(dumps(doc))
    _check_file(path, capsys)


@settings(FUZZ, max_examples=150)
@given(doc=st.dictionaries(st.text(min_size=1, max_size=10), VALUES, max_size=6))
def test_fuzz_arbitrary_documents_through_every_schema(tmp_path, doc):
    """Any TOML document through each schema (load_card with its KIND): ConfigError only."""
    path = tmp_path / "any.toml"
    path.write_text(dumps(doc))
    for kind in KINDS:
        with pytest.raises(ConfigError) as info:
            load_card(path, schema_for(kind))
        assert_one_line(info.value)


def _paths(node, prefix=()):
    """Every key path of a nested document (tables, keys, elements of arrays of tables)."""
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for k, v in items:
        yield prefix + (k,)
        if isinstance(v, dict) or (isinstance(v, list) and v and all(isinstance(x, dict) for x in v)):
            yield from _paths(v, prefix + (k,))


#: mutation -> weight; "scale" mostly stays in range and so reaches the physics loaders
MUTATIONS = {"scale": 4, "replace": 2, "nan": 1, "retype": 1, "delete": 1, "rename": 1}
FUZZ_EXAMPLES = {"material": 80, "surface": 40, "lubricant": 40, "tribosystem": 40, "scenario": 60, "sweep": 40}


def _scaled(old, factor, element):
    """``old`` (a number, or one element of a list of numbers) times ``factor``, same type."""
    if isinstance(old, list):
        out = list(old)
        if out:
            i = element % len(out)
            out[i] = _scaled(out[i], factor, 0)
        return out
    if isinstance(old, bool) or not isinstance(old, (int, float)):
        return old
    return type(old)(old * factor)


@pytest.mark.parametrize("kind", list(CARDS))
def test_fuzz_mutated_real_cards(tree, capsys, kind):
    """Delete a key, replace a value (random, NaN, another type), scale a number (often still in
    range, so the physics loaders see it), rename a key or table of a real card, then
    `formsim check` it: exit 0 or one error line."""
    src = tree / CARDS[kind]
    original = read_toml(src)
    paths = list(_paths(original))
    numbers = [p for p in paths if isinstance(_get(original, p), (int, float, list))]
    ops = [op for op, weight in MUTATIONS.items() for _ in range(weight)]

    @settings(FUZZ, max_examples=FUZZ_EXAMPLES[kind])
    @given(data=st.data())
    def fuzz(data):
        doc = json.loads(json.dumps(original))
        for _ in range(data.draw(st.integers(1, 3), label="n_mutations")):
            op = data.draw(st.sampled_from(ops), label="op")
            path = data.draw(st.sampled_from(numbers if op == "scale" else paths), label="path")
            try:
                parent = _get(doc, path[:-1])
                old = parent[path[-1]]
            except (KeyError, IndexError, TypeError):
                continue  # an earlier mutation removed it
            if op == "delete":
                del parent[path[-1]]
            elif op == "replace":
                parent[path[-1]] = data.draw(VALUES, label="value")
            elif op == "nan":
                parent[path[-1]] = data.draw(st.sampled_from([NAN, INF, -INF, [NAN], {"v": NAN}]))
            elif op == "scale":
                factor = data.draw(st.sampled_from([0, -1, 1e-6, 0.1, 0.5, 0.9, 0.99, 1.01, 1.1, 2, 10, 1e6]))
                parent[path[-1]] = _scaled(old, factor, data.draw(st.integers(0, 2), label="element"))
            elif op == "retype":
                parent[path[-1]] = data.draw(st.sampled_from([str(old), [old], {"x": old}, True, 7, 7.5]))
            elif isinstance(parent, dict):
                key = str(path[-1])
                name = data.draw(st.one_of(st.text(min_size=1, max_size=10), st.sampled_from(
                    [key.upper(), key[:-1] or "x", key + "s", key.replace("_", "")])), label="new_name")
                parent[name] = parent.pop(path[-1])
        out = src.with_name(f"fuzz_{kind}.toml")
        out.write_text(dumps(doc))
        _check_file(out, capsys)

    fuzz()


_OVERRIDE_KEYS = st.sampled_from(["elastic.E_MPa", "sheet.thickness_mm", "hardening.law", "hardening",
                                  "yield_locus.f_ps", "yield_locus.R", "name", "kind", "a.b.c", "sheet"])
_OVERRIDE_VALUES = st.one_of(st.text(max_size=15), VALUES.map(toml_value))


@settings(FUZZ, max_examples=150)
@given(items=st.lists(st.one_of(st.text(max_size=25),
                                st.builds(lambda k, v: f"{k}={v}", _OVERRIDE_KEYS, _OVERRIDE_VALUES)),
                      min_size=1, max_size=3))
def test_fuzz_set_overrides(tree, capsys, items):
    """Random ``--set`` strings on the material card: valid, or one line naming the problem."""
    argv = ["check", tree / CARDS["material"]]
    for item in items:
        argv += ["--set", item]
    rc = run_cli(argv)
    err = capsys.readouterr().err
    assert rc in (0, 2), err
    if rc == 2:
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err


_ARRAYS = st.one_of(
    st.integers(0, 3).flatmap(lambda nd: st.lists(st.integers(0, 4), min_size=nd, max_size=nd)).flatmap(
        lambda shape: st.sampled_from(["f8", "f4", "i4", "u1", "b1", "c16", "U3"]).map(
            lambda dt: np.zeros(shape, dtype=dt))),
    st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=1, max_size=5),
             min_size=1, max_size=4).filter(lambda r: len({len(x) for x in r}) == 1).map(np.array),
)


@settings(FUZZ, max_examples=120)
@given(suffix=st.sampled_from([".npy", ".npz", ".txt", ".csv", ".asc"]), data=st.data())
def test_fuzz_surface_files(tmp_path, suffix, data):
    """formsim.surface.read on random height files: a Surface, or a one-line ConfigError."""
    from formsim.surface import read

    path = tmp_path / f"fuzz{suffix}"
    how = data.draw(st.sampled_from(["bytes", "array", "text"] if suffix != ".npz" else ["bytes", "array"]))
    if how == "bytes":
        path.write_bytes(data.draw(st.binary(max_size=300)))
    elif how == "text":
        lines = data.draw(st.lists(st.one_of(
            st.text(max_size=30),
            st.builds(lambda k, v: f"# {k} = {v}", st.sampled_from(["pixel_size_mm", "unit", "periodic"]),
                      st.text(max_size=8)),
            st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=1, max_size=4).map(
                lambda r: " ".join(map(repr, r)))), max_size=6))
        path.write_text("\n".join(lines))
    elif suffix == ".npy":
        np.save(path, data.draw(_ARRAYS))
    else:
        # scalar metadata only: a non-scalar pixel_size_mm is the gap reported to the surface owner
        arrays = {"heights": data.draw(_ARRAYS)}
        extra = data.draw(st.fixed_dictionaries({}, optional={
            "pixel_size_mm": st.floats(allow_nan=True, allow_infinity=True),
            "periodic": st.booleans(), "unit": st.sampled_from(["mm", "um", "nm", "inch", ""]),
            "x_mm": _ARRAYS, "y_mm": _ARRAYS}))
        buf = io.BytesIO()
        np.savez(buf, **arrays, **extra)
        path.write_bytes(buf.getvalue())
    pixel = data.draw(st.sampled_from([None, 1e-3]), label="pixel_size_mm")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # no pixel size in the file: a warning, not the point here
            surface = read(path, pixel_size_mm=pixel)
    except ConfigError as exc:
        assert_one_line(exc)
        assert str(path) in str(exc)
    else:
        assert np.all(np.isfinite(surface.heights)) and surface.pixel_size_mm > 0


def test_the_toml_writer_round_trips():
    """The helper that writes the fuzzed cards writes what it was given (so the fuzz means it)."""
    doc = {"kind": "x", "a b": {"c": [1, 2.5, "s\x7f\n"], "d": {"e": True}}, "f": datetime.date(2013, 5, 1),
           "g": [{"h": -1e300}], "i": "ä"}
    assert tomllib.loads(dumps(doc)) == doc
    assert math.isnan(tomllib.loads(dumps({"n": NAN}))["n"])


def test_zip_with_a_broken_member_is_refused(tmp_path):
    """An .npz whose heights member is not an array (a zip that numpy opens, then fails)."""
    from formsim.surface import read

    path = tmp_path / "member.npz"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("heights.npy", b"not an array")
    with pytest.raises(ConfigError) as info:
        read(path)
    assert_one_line(info.value)
    assert "member.npz" in str(info.value)


_TRIPLE = lambda lo, hi: st.lists(st.floats(lo, hi), min_size=3, max_size=3)  # noqa: E731


@settings(FUZZ, max_examples=100)
@given(model=st.sampled_from(["vegter", "hill48"]), R=_TRIPLE(0.05, 20.0), f_un=_TRIPLE(0.1, 10.0),
       f_ps=_TRIPLE(0.1, 10.0), alpha_ps=_TRIPLE(0.0, 0.999), f_sh=_TRIPLE(0.1, 10.0),
       f_bi=st.floats(0.1, 10.0), rho_bi=st.floats(1e-3, 10.0),
       repair=st.sampled_from(["refuse", "replace_plane_strain"]))
def test_fuzz_yield_locus_data_in_range(tree, model, R, f_un, f_ps, alpha_ps, f_sh, f_bi, rho_bi, repair):
    """Any locus data the schema admits: a convex locus (finite, positive equivalent stress) or a
    ConfigError naming [yield_locus] and the key to blame, never another exception."""
    from formsim.material import load_material

    locus = dict(model=model, R=R, f_un=[1.0] + f_un[1:], f_ps=f_ps, alpha_ps=alpha_ps, f_sh=f_sh,
                 f_bi=f_bi, rho_bi=rho_bi, inconsistent_data=repair)
    try:
        material = load_material(tree / CARDS["material"], [("yield_locus", locus)])
    except ConfigError as exc:
        assert_one_line(exc)
        assert exc.table == "yield_locus"
        assert exc.key in ("f_un", "f_ps", "alpha_ps", "f_sh", "f_bi", "rho_bi")
        return
    s = material.yield_locus.equivalent_stress(np.array([100.0, 0.0, 50.0, -80.0, 30.0]),
                                               np.array([0.0, 100.0, 50.0, 80.0, -60.0]))
    assert np.all(np.isfinite(s)) and np.all(s > 0.0)


@settings(FUZZ, max_examples=40)
@given(Sq=st.floats(1e-6, 1e3), cx=st.floats(1e-6, 1e5), cy=st.floats(1e-6, 1e5),
       acf=st.sampled_from(["gaussian", "exponential"]), skewness=st.floats(-5.0, 5.0),
       excess=st.floats(1e-6, 49.0), pixel=st.floats(1e-6, 1e3), ny=st.sampled_from([1, 2, 16]),
       lay=st.floats(-180.0, 180.0))
def test_fuzz_synthetic_surface_cards_in_range(tree, Sq, cx, cy, acf, skewness, excess, pixel, ny, lay):
    """Any synthesis the schema admits: a finite surface of the card's grid, or a one-line
    ConfigError naming the card."""
    from formsim.surface import load_surface

    card = tree / CARDS["surface"]
    overrides = [("grid", {"nx": 16, "ny": ny, "pixel_size_um": pixel}),
                 ("surface.lay_angle_deg", lay),
                 ("synthesis", {"Sq_um": Sq, "correlation_length_x_um": cx, "correlation_length_y_um": cy,
                                "acf": acf, "skewness": skewness,
                                "kurtosis": min(50.0, skewness ** 2 + 1.0 + excess), "seed": 3})]
    try:
        with warnings.catch_warnings():
            # correlation lengths ~1e8 grids long: an all-NaN field (refused below) warns on the way
            warnings.simplefilter("ignore", RuntimeWarning)
            surface = load_surface(card, overrides)
    except ConfigError as exc:
        assert_one_line(exc)
        assert str(card) in str(exc)
        return
    assert surface.shape == (ny, 16) and np.all(np.isfinite(surface.heights))


def test_help_texts_have_examples_and_no_raw_markup(capsys):
    """`formsim --help` and every `formsim COMMAND --help`: a description, examples that start
    with the command itself, every positional argument explained, no reStructuredText markup."""
    from formsim.cli import COMMANDS, build_parser

    texts = {}
    for argv in ([], *([name] for name in COMMANDS)):
        assert run_cli([*argv, "--help"]) == 0
        texts[" ".join(argv)] = capsys.readouterr().out
    for command, text in texts.items():
        assert "``" not in text and ":func:" not in text, command
        examples = text.split("examples:\n", 1)[1].splitlines()
        assert examples and all(line.startswith(f"  formsim {command}".rstrip()) for line in examples if line), command
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, p in sub.choices.items():
        for action in p._actions:
            if not action.option_strings:  # positional arguments
                assert action.help, (name, action.dest)
    assert "  FILE " in texts["check"] and "card (.toml) or surface file" in texts["check"]

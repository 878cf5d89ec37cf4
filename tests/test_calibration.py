"""Calibration cards, their refusals, residuals, the point models and the card writer.

A bad calibration card (unknown parameter, a key that is not a number, a bound outside the
card's range, a target at a condition the model cannot evaluate, an empty or malformed CSV,
a proxy that names nothing) is refused with one ConfigError line naming file, table and key,
in Python and from the command line (exit status 2, no traceback). The residual rows follow
their definitions; the lubricated point friction is mu_b + alpha_lub eta v / (h p) (eq. 3.4,
3.11, 3.13 with p_lub = 0) and the boundary friction where the film is starved; the written
cards read back as the values they were written with.
"""
from __future__ import annotations

import math
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from formsim.calibration import Evaluator, load_calibration, write_cards
from formsim.calibration.cards import field_meta, start_values, toml_text
from formsim.calibration.evaluation import Row, lubricated_point
from formsim.cli import main as cli_main
from formsim.config import ConfigError
from formsim.config.tribosystem import TribosystemCard

ROOT = Path(__file__).resolve().parents[1]
#: the card these tests were written for (the DC06 card before the issue-22 calibration, whose
#: sheet is dc06_edt.toml; the calibration card starts from it too)
TRIBO = ROOT / "models" / "tribosystems" / "dc06_n6130_uncalibrated.toml"
#: small grids: one evaluation in a few tens of milliseconds
SMALL = ["sheet.grid.nx=64", "sheet.grid.ny=64", "tool.grid.nx=64", "tool.grid.ny=64",
         "tribosystem.surfaces.ploughing_size_px=64"]


def card_text(parameters: str = "", targets: str = "", extra: str = "") -> str:
    overrides = ", ".join(f'"{o}"' for o in SMALL)
    return (f'kind = "calibration"\nname = "t"\ntribosystem = "{TRIBO.as_posix()}"\n'
            f"overrides = [{overrides}]\n{extra}\n"
            + (parameters or '[[parameters]]\nkey = "tribosystem.model.shape_factor_chi"\n'
                             "lower = 0.5\nupper = 1.5\n")
            + (targets or '[[friction]]\nname = "f"\np_MPa = 10.0\nvalue = 0.16\nsigma = 0.005\n'))


def write(tmp_path: Path, text: str, name: str = "cal.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def refused(tmp_path, text, *pieces) -> str:
    with pytest.raises(ConfigError) as err:
        load_calibration(write(tmp_path, text))
    line = err.value.one_line()
    assert "\n" not in line
    for p in pieces:
        assert p in line, line
    return line


def test_a_good_card_loads_with_its_start_values(tmp_path):
    cal = load_calibration(write(tmp_path, card_text()))
    assert start_values(cal) == [0.8]             # the card's chi
    assert cal.paths["sheet"].name == "dc06_edt.toml"
    assert cal.data["sheet"]["grid"]["nx"] == 64  # the fixed overrides are applied


def test_unknown_parameter(tmp_path):
    text = card_text('[[parameters]]\nkey = "tribosystem.model.no_such_key"\nlower = 0\nupper = 1\n')
    refused(tmp_path, text, "[parameters] tribosystem.model.no_such_key", "unknown parameter",
            "allowed here")


def test_parameter_in_an_unknown_card_or_not_a_number(tmp_path):
    refused(tmp_path, card_text('[[parameters]]\nkey = "lubricant.viscosity"\nlower = 0\nupper = 1\n'),
            "[parameters] key", "starts with one of tribosystem, sheet, tool")
    refused(tmp_path, card_text('[[parameters]]\nkey = "tribosystem.model.connectivity"\nlower = 0\nupper = 1\n'),
            "is not a number")
    refused(tmp_path, card_text('[[parameters]]\nkey = "sheet.grid"\nlower = 0\nupper = 1\n'),
            "is not a number")


def test_bound_outside_the_cards_range(tmp_path):
    # chi is (0, 10] in the tribosystem schema
    line = refused(tmp_path, card_text('[[parameters]]\nkey = "tribosystem.model.shape_factor_chi"\n'
                                       "lower = 0.0\nupper = 1.0\n"),
                   "[parameters] tribosystem.model.shape_factor_chi", "lower = 0.0", "(0.0, 10.0]")
    assert "outside the card's range" in line
    refused(tmp_path, card_text('[[parameters]]\nkey = "sheet.synthesis.kurtosis"\nlower = 3\nupper = 80\n'),
            "upper = 80", "outside the card's range")


def test_bounds_that_break_a_cross_field_rule_of_the_card(tmp_path):
    # kurtosis 1.5 is impossible with the sheet card's skewness -1.5 (Sku > Ssk^2 + 1)
    refused(tmp_path, card_text('[[parameters]]\nkey = "sheet.synthesis.kurtosis"\nlower = 1.5\nupper = 8\n'),
            "at 1.5", "kurtosis")


def test_parameter_bounds_and_start(tmp_path):
    refused(tmp_path, card_text('[[parameters]]\nkey = "tribosystem.model.shape_factor_chi"\nlower = 1.0\n'
                                "upper = 0.5\n"), "[parameters] upper", "must exceed lower")
    refused(tmp_path, card_text('[[parameters]]\nkey = "tribosystem.model.shape_factor_chi"\nlower = 0.5\n'
                                "upper = 1.0\nstart = 2.0\n"), "[parameters] start", "outside")
    refused(tmp_path, card_text('[[parameters]]\nkey = "tribosystem.boundary_layer.n"\nlower = 0.0\n'
                                'upper = 1.0\nscale = "log"\n'), "needs lower > 0")


@pytest.mark.parametrize("target, pieces", [
    ('[[friction]]\nname = "f"\np_MPa = 800.0\nvalue = 0.1\nsigma = 0.01\n', ("[friction] p_MPa", "(0.0, 500.0]")),
    ('[[friction]]\nname = "f"\np_MPa = 10.0\nstrain = 0.9\nvalue = 0.1\nsigma = 0.01\n', ("strain", "[0.0, 0.5]")),
    ('[[starvation]]\nname = "s"\namount_g_m2 = 0.6\nstarved = true\nstates = [[10.0, 0.9]]\n',
     ("[starvation] states", "outside the model's range")),
    ('[[starvation]]\nname = "s"\namount_g_m2 = 0.6\nstarved = true\nstates = [[10.0]]\n',
     ("expected [p_MPa, strain]",)),
    ('[[stribeck]]\nname = "s"\nspeed_mm_s = 10.0\nsettings = ["no_such=1"]\nvalue = 0.1\nsigma = 0.01\n',
     ("[stribeck] settings", "no_such")),
    ('[[friction]]\nname = "f"\np_MPa = 10.0\nvalue = 0.1\nlower = 0.05\nsigma = 0.01\n', ("not both",)),
    ('[[friction]]\nname = "f"\np_MPa = 10.0\nsigma = 0.01\n', ("give a value or lower / upper bounds",)),
    ('[[friction]]\nname = "f"\npressure = 10.0\nvalue = 0.1\nsigma = 0.01\n', ("[friction] pressure", "unknown key")),
    ('[[surface]]\nname = "s"\nmeasure = "roughness"\nvalue = 1.0\nsigma = 0.1\n', ("[surface] measure", "not allowed")),
])
def test_targets_at_conditions_the_model_cannot_evaluate(tmp_path, target, pieces):
    refused(tmp_path, card_text(targets=target), *pieces)


def test_duplicate_target_names_and_proxies(tmp_path):
    two = '[[friction]]\nname = "f"\np_MPa = 10.0\nvalue = 0.1\nsigma = 0.01\n'
    refused(tmp_path, card_text(targets=two + two), "used twice")
    forming = ('[[forming]]\nname = "run"\nscenario = "' + (ROOT / "scenarios" / "tophat.toml").as_posix()
               + '"\nmeasure = "max_p_lub_MPa"\nproxy = "nothing"\nlower = 1.0\nsigma = 1.0\n')
    refused(tmp_path, card_text(targets=two + forming), "[forming] proxy", "'nothing'")
    bad_run = forming.replace('proxy = "nothing"\n', 'overrides = ["process.stroke_mm=-5"]\n')
    refused(tmp_path, card_text(targets=two + bad_run), "[forming] scenario", "stroke_mm")


def csv_target(path: Path) -> str:
    return f'[[friction_csv]]\nname = "rft"\nfile = "{path.as_posix()}"\n'


def test_csv_files_are_checked(tmp_path):
    empty = tmp_path / "empty.csv"
    empty.write_text("pressure_MPa,speed_mm_s,mu,mu_sd\n")
    refused(tmp_path, card_text(targets=csv_target(empty)), "empty.csv", "no data rows", "'rft'")
    nothing = tmp_path / "nothing.csv"
    nothing.write_text("")
    refused(tmp_path, card_text(targets=csv_target(nothing)), "nothing.csv", "no data rows")
    missing = tmp_path / "missing.csv"
    missing.write_text("pressure_MPa,speed_mm_s,mu\n10,100,0.15\n")
    refused(tmp_path, card_text(targets=csv_target(missing)), "missing.csv", "mu_sd", "missing column")
    far = tmp_path / "far.csv"
    far.write_text("# RFT\npressure_MPa,speed_mm_s,mu,mu_sd\n10,100,0.15,0.01\n1000,100,0.15,0.01\n")
    refused(tmp_path, card_text(targets=csv_target(far)), "far.csv", "pressure_MPa", "row 2", "outside")
    text = tmp_path / "text.csv"
    text.write_text("pressure_MPa,speed_mm_s,mu,mu_sd\n10,fast,0.15,0.01\n")
    refused(tmp_path, card_text(targets=csv_target(text)), "speed_mm_s", "'fast' is not a number")
    zero = tmp_path / "zero.csv"
    zero.write_text("pressure_MPa,speed_mm_s,mu,mu_sd\n10,100,0.15,0\n")
    refused(tmp_path, card_text(targets=csv_target(zero)), "mu_sd", "outside")
    good = tmp_path / "good.csv"
    good.write_text("# two RFT points\npressure_MPa,speed_mm_s,mu,mu_sd,strain\n10,100,0.15,0.01,\n"
                    "40,50,0.12,0.02,0.1\n")
    cal = load_calibration(write(tmp_path, card_text(targets=csv_target(good))))
    assert [(r["pressure_MPa"], r["strain"], r["mu_sd"]) for r in cal.csv_rows["rft"]] == [
        (10.0, 0.0, 0.01), (40.0, 0.1, 0.02)]


def test_the_command_line_refuses_in_one_line(tmp_path, capsys):
    path = write(tmp_path, card_text('[[parameters]]\nkey = "tribosystem.model.chi"\nlower = 0.5\nupper = 1\n'))
    assert cli_main(["calibrate", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown parameter" in err[0] and "[parameters] tribosystem.model.chi" in err[0]
    proc = subprocess.run([sys.executable, "-m", "formsim", "calibrate", str(path), "--out",
                           str(tmp_path / "out")], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_field_meta_walks_the_schema():
    tp, meta = field_meta(TribosystemCard, "model.asperity_density.floor_1_mm")
    assert tp is float and (meta["lo"], meta["hi"]) == (0.0, 1e5)
    with pytest.raises(KeyError, match="is a value, not a table"):
        field_meta(TribosystemCard, "name.x")


def test_residual_rows():
    v = Row("a", "a", "friction", "", "-", 0.17, None, None, 0.005)
    assert v.residual(0.16) == pytest.approx(-2.0)
    assert v.residual(0.16, shift=-0.01) == pytest.approx(0.0)
    b = Row("b", "b", "forming", "", "", None, 0.02, 0.5, 0.02)
    assert b.residual(0.3) == 0.0 and b.residual(0.0) == pytest.approx(-1.0)
    assert b.residual(0.54) == pytest.approx(2.0)
    assert Row("c", "c", "x", "", "", None, None, -0.1, 0.05).residual(0.0) == pytest.approx(2.0)
    assert v.residual(math.nan) > 10.0


def test_lubricated_point_friction_is_boundary_plus_couette_shear(tmp_path):
    cal = load_calibration(write(tmp_path, card_text()))
    tribo, _, _ = Evaluator(cal).build([0.8])
    from formsim.friction import evaluate
    from formsim.lubrication.film import film_thickness

    r = evaluate(tribo, 20.0, 0.0)
    h, alpha_lub = (float(a) for a in film_thickness(tribo.film, r.s_mm, 0.0))
    eta = tribo.lubricant.viscosity_MPa_s
    mu, h_got = lubricated_point(tribo, r, 300.0, 4.0)          # 4.44 um applied: not starved
    assert h_got == h and h < 4.0 / 0.9e3
    assert mu == pytest.approx(r.mu + alpha_lub * eta * 300.0 / h / 20.0, rel=1e-12)
    assert lubricated_point(tribo, r, 300.0, 0.1)[0] == r.mu     # starved: boundary friction
    assert lubricated_point(tribo, r, 300.0, None)[0] == r.mu    # no lubricant given
    assert lubricated_point(tribo, r, 0.0, 4.0)[0] == r.mu       # no sliding speed


def test_evaluation_of_every_cheap_kind(tmp_path):
    good = tmp_path / "good.csv"
    good.write_text("pressure_MPa,speed_mm_s,mu,mu_sd\n10,100,0.15,0.01\n")
    targets = (csv_target(good)
               + '[[friction]]\nname = "f"\np_MPa = 10.0\nvalue = 0.16\nsigma = 0.005\n'
               + '[[starvation]]\nname = "s"\namount_g_m2 = 0.6\nstarved = true\nstates = [[10.0, 0.0], [50.0, 0.1]]\n'
               + '[[stribeck]]\nname = "str"\nspeed_mm_s = 100.0\nsettings = ["n_table=8", "n_elements=10"]\n'
                 "value = 0.1\nsigma = 0.01\n"
               + '[[surface]]\nname = "sq"\nmeasure = "Sq_um"\nvalue = 1.9\nsigma = 0.1\n')
    cal = load_calibration(write(tmp_path, card_text(targets=targets)))
    ev = Evaluator(cal).evaluate([0.8])
    assert not ev.error
    names = [r.name for r in Evaluator(cal).rows]
    assert names == ["f", "rft[0]", "s[0]", "s[1]", "str", "sq"]
    got = dict(zip(names, ev.model))
    assert got["f"] == got["rft[0]"]                    # N6130 at 10 MPa: starved -> boundary
    assert got["sq"] == pytest.approx(1.9, rel=1e-9)    # synthesis hits Sq exactly
    h = ev.details[2]["h_um"]
    assert got["s[0]"] == pytest.approx(math.log(h / (0.6 / 0.9)), rel=1e-12)
    assert 0.0 < got["str"] < 0.2


def test_failed_evaluations_are_flagged_not_raised(tmp_path):
    cal = load_calibration(write(tmp_path, card_text('[[parameters]]\nkey = "sheet.synthesis.kurtosis"\n'
                                                     "lower = 3.26\nupper = 8\n")))
    ev = Evaluator(cal).evaluate([3.0])                 # below Ssk^2 + 1 = 3.25: impossible
    assert "kurtosis" in ev.error and np.all(np.isnan(ev.model))


@settings(max_examples=40, deadline=None)
@given(st.dictionaries(st.text("abcxyz_", min_size=1, max_size=6),
                       st.one_of(st.floats(allow_nan=False, allow_infinity=False), st.integers(-10**6, 10**6),
                                 st.booleans(), st.text(max_size=12),
                                 st.lists(st.text(max_size=5), max_size=3),
                                 st.dictionaries(st.text("pq", min_size=1, max_size=3),
                                                 st.floats(allow_nan=False, allow_infinity=False), max_size=3)),
                       max_size=6))
def test_toml_writer_round_trips(doc):
    assert tomllib.loads(toml_text(doc, header=["a comment", "another"])) == doc


def test_written_cards_read_back(tmp_path):
    text = card_text('[[parameters]]\nkey = "tribosystem.model.shape_factor_chi"\nlower = 0.5\nupper = 1.5\n'
                     '[[parameters]]\nkey = ["sheet.synthesis.correlation_length_x_um", '
                     '"sheet.synthesis.correlation_length_y_um"]\nlower = 6\nupper = 9\n')
    cal = load_calibration(write(tmp_path, text))
    paths = write_cards(cal, [1.234, 8.0], tmp_path / "cards", "x", name="fitted", header=["provenance"])
    assert set(paths) == {"tribosystem", "sheet", "tool"}
    from formsim.friction import load_tribosystem

    tribo = load_tribosystem(paths["tribosystem"])
    assert tribo.card.model.shape_factor_chi == 1.234 and tribo.card.name == "fitted"
    sheet = tomllib.loads(paths["sheet"].read_text())
    assert sheet["synthesis"]["correlation_length_x_um"] == 8.0 == sheet["synthesis"]["correlation_length_y_um"]
    assert sheet["grid"]["nx"] == 64 and paths["sheet"].read_text().startswith("# provenance")
    # the same tribosystem the evaluator builds from the calibration card
    ref, _, _ = Evaluator(cal).build([1.234, 8.0])
    assert np.array_equal(ref.plough_sheet_mm, tribo.plough_sheet_mm)
    assert np.array_equal(ref.grid.phi, tribo.grid.phi)
    # and `formsim check` takes the written cards as valid tribosystem and surface cards
    for key in ("tribosystem", "sheet", "tool"):
        assert cli_main(["check", str(paths[key])]) == 0, key


THESIS = ROOT / "models" / "calibrations"


@pytest.mark.parametrize("name", ["dc06_thesis.toml", "dc06_thesis_johnson.toml"])
def test_the_thesis_cards_load_cite_their_sources_and_have_a_cheap_default_budget(name):
    """Every target of the DC06 cards says where in Hol (2013) it comes from, and the card's own
    [fit] is the cheap budget (a few minutes on one core): at most ~80 evaluations of the cheap
    targets (scan, least-squares fits, the uncertainty's Jacobian), one process, no forming runs
    and no Pareto sweep unless asked for with --set."""
    import re

    cal = load_calibration(THESIS / name)
    card = cal.card
    for group in card.target_groups():
        for t in group:
            assert re.search(r"Hol 2013, section \d\.\d", t.source), (t.name, t.source)
    fit = card.fit
    n = len(card.parameters)
    evaluations = (2 ** math.ceil(math.log2(fit.starts)) + 1 if fit.method == "global" else 0) \
        + fit.local_fits * fit.max_evaluations + n + 1
    assert evaluations <= 80 and fit.workers == 1
    assert not fit.forming and not fit.pareto_sweep


# -------------------------------------------------------- the lubricant-pressure bound
#: Rayleigh's step film: outlet film h0, inlet film a h0 over the fraction lam of the length
STEP_A = ((2.0 + 12.0 ** 0.5) / 4.0) ** 2                     # 1.866: root of 2 s^3 - 3 s - 1 = 0, a = s^2
STEP_LAM = STEP_A ** 1.5 / (1.0 + STEP_A ** 1.5)              # 0.718
STEP_C = 6.0 * (STEP_A - 1.0) / (1.0 + STEP_A ** 1.5) ** 2    # 0.412


def _reynolds_peak(x, h, U=50.0, eta=23e-9):
    from formsim.lubrication import solve_reynolds_1d

    return float(solve_reynolds_1d(x, h, U, 0.0, eta).max())


def test_rayleigh_step_reaches_the_bound():
    """docs/calibration.md, "The DC06 thesis calibration": no smooth steady film h >= h0 over a
    length L with p = 0 at both ends carries more than 0.412 eta U L / h0^2; the step film of
    Rayleigh reaches it (formsim's Reynolds solver within its P1 error on 4000 elements)."""
    L, h0 = 3.3, 0.667e-3
    x = np.linspace(0.0, L, 4001)
    h = np.where(x < STEP_LAM * L, STEP_A * h0, h0)
    bound = STEP_C * 23e-9 * 50.0 * L / h0 ** 2
    assert STEP_C == pytest.approx(0.4125, abs=1e-4)
    assert bound == pytest.approx(3.52, abs=0.01)          # MPa: N6130, 50 mm/s, the die-shoulder zone
    assert _reynolds_peak(x, h) == pytest.approx(bound, rel=0.01)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(1.0, 6.0), min_size=3, max_size=12))
def test_no_film_above_h0_beats_the_bound(ratios):
    L, h0 = 3.3, 0.667e-3
    knots = np.linspace(0.0, L, len(ratios))
    x = np.linspace(0.0, L, 801)
    h = h0 * np.interp(x, knots, ratios)
    assert _reynolds_peak(x, h) <= STEP_C * 23e-9 * 50.0 * L / h0 ** 2 * 1.001


@pytest.mark.parametrize("card", ["dc06_n6130.toml", "dc06_pls100t.toml"])
def test_the_default_calibrated_cards_give_the_friction_their_header_reports(card):
    """models/tribosystems/dc06_n6130.toml, the default DC06 card since issue 22, is the DC06
    thesis calibration with the real budget (docs/calibration.md "Results"), and dc06_pls100t.toml
    the same card with PLS100T (the calibration's [[output.variants]]): valid tribosystem cards
    whose boundary friction at the section 5.2.2 states is what the provenance header reports (4
    digits; the boundary friction does not depend on the lubricant), so the header's residuals
    are those of the cards as shipped."""
    import re

    from formsim.friction import evaluate_strains, load_tribosystem

    path = ROOT / "models" / "tribosystems" / card
    header = path.read_text()
    tribo = load_tribosystem(path)
    lubricant = card.removesuffix(".toml").split("_")[1]
    assert f'card = "../lubricants/{lubricant}.toml"' in header
    states = {"A1 flat die": (10.5, 0.0), "A2 shoulder exit": (70.0, 0.06), "mid-shoulder": (23.0, 0.065)}
    for name, (p, e) in states.items():
        reported = float(re.search(rf"#   {name}: ([0-9.]+) / ", header).group(1))
        mu = evaluate_strains(tribo, p, [e])[0].mu
        assert mu == pytest.approx(reported, abs=6e-5), name
    assert re.search(r"Calibrated by formsim .*\n# calibration card inputs hash [0-9a-f]+", header)
    # the provenance names the calibration card as run (its inputs hash covers the scenario of
    # the forming targets, whose default tribosystem is now this card, so the hash is that of
    # the commit it names, not of the present tree); its --set changes are valid on the card
    line = next(ln for ln in header.splitlines() if "calibration card inputs hash" in ln)
    sets = line.split("; --set ", 1)[1].split()
    cal = load_calibration(THESIS / "dc06_thesis.toml", sets)
    assert Path(cal.card.tribosystem).name == "dc06_n6130_uncalibrated.toml"
    assert "base tribosystem dc06_n6130.toml" in line and "commit 9390327" in line

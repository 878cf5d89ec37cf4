"""The fit recovers known parameters, reports honest uncertainties, and writes what it fitted.

Synthetic data: friction targets made from a card with known parameters (chi = 1.1, C = 0.47 Pa)
at eight (p, strain) states, with seeded noise of the stated sigma, are fitted from the thesis'
values (chi 0.8, C 0.38 Pa). The fit must return the known values within 3 of its reported
standard deviations (from the Jacobian), and those must be small against the bounds (the test
can fail both ways). Without noise the fit lands on the known values to a small fraction of
sigma. The command line then writes the report and cards, and the written card evaluates to
the fit's model values exactly.
"""
from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest

from formsim.calibration import Evaluator, calibrate, load_calibration
from formsim.cli import main as cli_main

ROOT = Path(__file__).resolve().parents[1]
#: the card the calibration tests were written for (the DC06 card before the issue-22 calibration)
TRIBO = ROOT / "models" / "tribosystems" / "dc06_n6130_uncalibrated.toml"
SMALL = ["sheet.grid.nx=96", "sheet.grid.ny=96", "tool.grid.nx=96", "tool.grid.ny=96",
         "tribosystem.surfaces.ploughing_size_px=96"]
STATES = [(5.0, 0.0), (10.0, 0.0), (20.0, 0.0), (40.0, 0.0), (20.0, 0.05), (60.0, 0.05),
          (100.0, 0.1), (150.0, 0.1)]
TRUE = {"tribosystem.model.shape_factor_chi": 1.1, "tribosystem.boundary_layer.C_Pa": 0.47}
SIGMA = 0.002


def card(values: list[float] | None, *, method: str = "local") -> str:
    overrides = ", ".join(f'"{o}"' for o in SMALL)
    text = (f'kind = "calibration"\nname = "synthetic"\ntribosystem = "{TRIBO.as_posix()}"\n'
            f"overrides = [{overrides}]\n"
            '[[parameters]]\nkey = "tribosystem.model.shape_factor_chi"\nlower = 0.5\nupper = 1.6\n'
            '[[parameters]]\nkey = "tribosystem.boundary_layer.C_Pa"\nlower = 0.25\nupper = 0.6\n')
    for i, (p, e) in enumerate(STATES):
        value = 0.15 if values is None else float(values[i])
        text += (f'[[friction]]\nname = "s{i}"\np_MPa = {p}\nstrain = {e}\nvalue = {value!r}\nsigma = {SIGMA}\n'
                 f'source = "synthetic {i}"\n')
    text += (f'[fit]\nmethod = "{method}"\nworkers = 1\nstarts = 4\nlocal_fits = 1\nmax_evaluations = 60\n'
             "diff_step = 0.02\nxtol = 1e-6\nftol = 1e-8\n"
             '[output]\ncard_name = "fitted"\n')
    return text


@pytest.fixture(scope="module")
def truth(tmp_path_factory):
    """Model values of the STATES at the TRUE parameters."""
    path = tmp_path_factory.mktemp("truth") / "cal.toml"
    path.write_text(card(None))
    cal = load_calibration(path)
    ev = Evaluator(cal).evaluate([TRUE["tribosystem.model.shape_factor_chi"],
                                  TRUE["tribosystem.boundary_layer.C_Pa"]])
    assert not ev.error
    return ev.model


def fitted(tmp_path, values, method="local"):
    path = tmp_path / "cal.toml"
    path.write_text(card(list(values), method=method))
    cal = load_calibration(path)
    return calibrate(cal, tmp_path / "out", workers=1, log=lambda *a: None)


def test_noise_free_targets_give_back_the_parameters(tmp_path, truth):
    res = fitted(tmp_path, truth)
    err = res.values - np.array(list(TRUE.values()))
    sigma = res.uncertainty.sigma
    assert np.all(np.abs(err) <= 0.3 * sigma), (res.values, sigma)
    assert np.all(sigma < 0.15 * np.array([1.1, 0.35]))    # well determined against the bound ranges
    assert 0.5 * float(res.residuals @ res.residuals) < 0.5


@pytest.mark.parametrize("seed", [1, 2])
def test_noisy_targets_fitted_back_within_the_reported_uncertainty(tmp_path, truth, seed):
    noise = np.random.default_rng(seed).normal(0.0, SIGMA, truth.size)
    res = fitted(tmp_path, truth + noise, method="global")
    err = res.values - np.array(list(TRUE.values()))
    sigma = res.uncertainty.sigma
    assert np.all(np.abs(err) <= 3.0 * sigma), (res.values, sigma)
    # the residual scatter is the noise that was put in (chi^2 per degree of freedom ~ 1)
    assert 0.2 < res.uncertainty.reduced_chi2 < 3.0
    corr = res.uncertainty.correlation
    assert corr.shape == (2, 2) and np.allclose(np.diag(corr), 1.0) and abs(corr[0, 1]) < 1.0


def test_command_line_writes_the_report_and_a_card_that_reproduces_the_fit(tmp_path, truth, capsys):
    path = tmp_path / "cal.toml"
    path.write_text(card(list(truth)))
    assert cli_main(["calibrate", str(path), "--out", str(tmp_path / "out"), "--workers", "1"]) == 0
    out = tmp_path / "out"
    for name in ("calibration.json", "targets.csv", "parameters.csv", "correlation.csv",
                 "sensitivity.csv", "history.csv", "targets.png", "model.png", "correlation.png"):
        assert (out / name).is_file(), name
    rec = json.loads((out / "calibration.json").read_text())
    assert [p["name"] for p in rec["parameters"]] == list(TRUE)
    assert rec["timings"]["cpu_s"] > 0.0 and rec["timings"]["evaluations"] >= 3
    assert len(rec["targets"]) == len(STATES) and all(t["kind"] == "friction" for t in rec["targets"])
    text = (out / "cards" / "fitted.toml").read_text()
    assert text.startswith("# Calibrated by formsim") and "inputs hash" in text and "s7:" in text
    written = tomllib.loads(text)
    chi = written["model"]["shape_factor_chi"]
    assert chi == pytest.approx(rec["parameters"][0]["value"], rel=0, abs=0)
    from formsim.friction import evaluate, load_tribosystem

    tribo = load_tribosystem(out / "cards" / "fitted.toml")
    mu = [evaluate(tribo, p, e).mu for p, e in STATES]
    assert mu == pytest.approx([t["model"] for t in rec["targets"]], rel=1e-12)
    printed = capsys.readouterr().out
    assert "s0" in printed and "CPU" in printed
    # the residual table: target, model, residual, weight and source of every row
    line = next(ln for ln in printed.splitlines() if ln.strip().startswith("s7 "))
    assert "synthetic 7" in line and f"{SIGMA ** -2:.3g}" in line
    import csv

    with open(out / "targets.csv") as f:
        table = [r for r in csv.DictReader(ln for ln in f if not ln.startswith("#"))]
    assert [r["source"] for r in table] == [f"synthetic {i}" for i in range(len(STATES))]
    assert all(float(r["weight"]) == pytest.approx(SIGMA ** -2) for r in table)
    assert [float(r["residual"]) for r in table] == pytest.approx([t["residual"] for t in rec["targets"]], rel=1e-5)
    # provenance: the calibration card, its hash, the seed, formsim's version and commit
    prov = rec["provenance"]
    assert prov["calibration_card"] == str(path.resolve()) and prov["seed"] == 0
    assert prov["formsim_version"] and len(prov["calibration_inputs_hash"]) >= 8
    assert prov["formsim_commit"] is None or len(prov["formsim_commit"].split("+")[0]) == 40
    assert "Sobol seed 0" in text and "commit " in text


def test_forming_targets_off_are_listed_not_run(tmp_path, truth):
    """fit.forming = false (a cheap budget): the forming target is reported without a model value
    or residual, and no forming run is made."""
    path = tmp_path / "cal.toml"
    text = card(list(truth)).replace("[fit]\n", '[[forming]]\nname = "run"\nscenario = "'
                                     + (ROOT / "scenarios" / "tophat.toml").as_posix()
                                     + '"\nmeasure = "max_p_lub_MPa"\nlower = 1.0\nsigma = 1.0\n[fit]\n')
    path.write_text(text.replace("max_evaluations = 60", "max_evaluations = 6\nforming = false"))
    res = calibrate(load_calibration(path), tmp_path / "out", workers=1, log=lambda *a: None)
    assert np.isnan(res.forming_model).all() and np.isnan(res.forming_residuals).all()
    assert not (tmp_path / "out" / "forming").exists()
    from formsim.calibration import write_report

    rec = write_report(res, tmp_path / "out")
    run = next(t for t in rec["targets"] if t["name"] == "run")
    assert run["model"] is None and run["residual"] is None and (tmp_path / "out" / "targets.png").is_file()

"""Mixed-lubrication test case and Stribeck curves (Hol 2013 section 3.5.3, Fig. 3.13-3.15).

The solver's physics is checked on the card it was written for, the DC06 / EDT / ground-tool /
N6130 card before the issue-22 calibration (models/tribosystems/dc06_n6130_uncalibrated.toml,
whose thresholds and film numbers the docstrings quote); the default, calibrated card
(dc06_n6130.toml) is checked against the thesis' curve at its ends. The viscosity of Table 3.1
(60 mPa s) as in the thesis' test case.
"""
import csv
import json

import numpy as np
import pytest

from formsim.lubrication.reynolds import solve_reynolds_1d
from formsim.lubrication.stribeck import (boundary_response, solve_mixed, stribeck_curve,
                                          stribeck_number, transition_L)

ETA = 60e-9                                   # MPa s (Table 3.1)
SPEEDS = np.geomspace(1.0, 1500.0, 12)        # mm/s


@pytest.fixture(scope="module")
def card():
    from pathlib import Path
    return Path(__file__).resolve().parents[1] / "models/tribosystems/dc06_n6130_uncalibrated.toml"


@pytest.fixture(scope="module")
def tribo(card):
    from formsim.friction import load_tribosystem
    return load_tribosystem(card)


@pytest.fixture(scope="module")
def response(tribo):
    from formsim.friction.boundary import evaluate
    return boundary_response(tribo, 50.0, evaluate, n=30)


def test_film_agrees_with_boundary_model_contact_area(response, tribo):
    """alpha_lub of the film table (eq. 3.12, integrated from below, F linear in a cell of the
    height grid) and the boundary model's real contact area (eq. 2.21, integrated from above,
    phi linear in a cell) split phi(z) at s: they sum to one within the difference of the two
    rules in a cell, max|phi'| dz^2 / 8."""
    g = tribo.grid
    dz = g.z[1] - g.z[0]
    bound = np.abs(np.diff(g.phi)).max() / dz * dz ** 2 / 8.0
    assert np.abs(response.alpha_lub + response.alpha - 1.0).max() <= bound + 1e-12
    assert np.all(np.diff(response.h_mm) < 0)            # more load, thinner film


def test_fixed_point_is_converged(response):
    r = solve_mixed(response, 800.0, ETA, tol=1e-7)
    assert r.converged and r.residual <= 1e-7
    _, h, _ = response.at(r.p_nom_MPa - r.p_lub_MPa)
    again = solve_reynolds_1d(r.x_mm, h, 800.0, 0.0, ETA, sq=response.sq_mm, gamma=1.0)
    assert np.abs(np.clip(again, 0, r.p_nom_MPa) - r.p_lub_MPa).max() <= 1e-7 * 50.0 * 1.0001
    assert r.lift > 0.3


def test_low_speed_is_boundary_friction(response):
    """At 1 mm/s the lubricant carries almost nothing: mu -> boundary friction of the tribosystem."""
    r = solve_mixed(response, 1.0, ETA)
    mu_b, _, _ = response.at(r.p_nom_MPa)
    assert r.lift < 2e-3
    assert r.mu_mean == pytest.approx(np.trapezoid(mu_b, r.x_mm) / 10.0, rel=2e-3)


@pytest.fixture(scope="module")
def base_curve(response):
    return stribeck_curve(response, SPEEDS, ETA)


def test_friction_falls_with_speed(base_curve):
    mu = np.array([r.mu_mean for r in base_curve])
    assert all(r.converged for r in base_curve)
    assert np.all(np.diff(mu) < 1e-9)
    assert mu[0] > 0.13                 # boundary friction of this tribosystem (0.138)
    assert mu[-1] < 0.5 * mu[0]         # 0.060; thesis: 0.15 -> 0.04 with its boundary model


def inlet_floor(response, p_in=5.0, p_out=50.0):
    """High-speed limit of mu_mean with p_lub = 0 at the inlet: the asperities keep carrying the
    inlet pressure, p_sol -> p_in, so mu(x) -> mu_b(p_in) p_in / p_nom(x) and its mean over the
    linear pressure rise is mu_b(p_in) p_in ln(p_out / p_in) / (p_out - p_in)."""
    mu_in = float(response.at(np.array([p_in]))[0][0])
    return mu_in * p_in * np.log(p_out / p_in) / (p_out - p_in)


def test_high_speed_limit_is_the_inlet_floor(response):
    """Where the curve goes (the thesis' 0.04 is this floor for mu_b = 0.15): faster sliding
    approaches mu_b(p_in) p_in ln(p_out/p_in) / (p_out - p_in) from above, the asperity pressure
    away from the outlet tends to p_in, and the lubricant shear stays a small part of mu at 1500 mm/s."""
    from formsim.lubrication.stribeck import inlet_floor_mu

    floor = inlet_floor(response)
    assert inlet_floor_mu(response, 5.0, 50.0) == pytest.approx(floor, rel=1e-12)
    rs = [solve_mixed(response, v, ETA) for v in (300.0, 1500.0, 5000.0)]
    excess = [r.mu_mean - floor for r in rs]
    assert 0.0 < excess[2] < excess[1] < excess[0]
    assert excess[1] < 0.3 * excess[0]                   # 1500 mm/s: most of the way down
    interior = slice(1, 31)                              # x <= 7.5 mm of 10, away from the outlet
    assert np.allclose(rs[2].p_sol_MPa[interior], 5.0, rtol=0.02)
    fast = rs[1]                                         # lubricant shear at 1500 mm/s
    assert np.trapezoid(fast.alpha_lub * fast.tau_lub_MPa / fast.p_nom_MPa, fast.x_mm) / 10.0 < 0.1 * floor


def test_stribeck_number(base_curve, response):
    L = np.array([r.L for r in base_curve])
    assert np.allclose(L, ETA * SPEEDS / (27.5 * response.sa_mm), rtol=1e-12)
    assert stribeck_number(ETA, 100.0, 27.5, response.sa_mm) == pytest.approx(L[0] * 100.0)


def test_pressure_and_film_rise_with_speed(response):
    """Fig. 3.13: faster sliding builds more lubricant pressure and a thicker film."""
    rs = [solve_mixed(response, v, ETA) for v in (100.0, 200.0, 300.0)]
    for slow, fast in zip(rs, rs[1:]):
        assert np.all(fast.p_lub_MPa[1:-1] > slow.p_lub_MPa[1:-1])
        assert np.all(fast.h_mm[1:-1] > slow.h_mm[1:-1])
        assert fast.mu_mean < slow.mu_mean


def test_larger_pressure_rise_shifts_transition_to_lower_L(response):
    """Fig. 3.15 (left): dp_nom = 10, 20, 40 MPa at p_in = 5 MPa."""
    Ls = [transition_L(stribeck_curve(response, SPEEDS, ETA, p_out_MPa=5.0 + dp)) for dp in (10, 20, 40)]
    assert Ls[0] > Ls[1] > Ls[2]


def test_longer_contact_shifts_transition_to_lower_L(response):
    """Fig. 3.15 (right): l = 5, 10, 20 mm at the same pressures."""
    Ls = [transition_L(stribeck_curve(response, SPEEDS, ETA, length_mm=l)) for l in (5.0, 10.0, 20.0)]
    assert Ls[0] > Ls[1] > Ls[2]


def test_cli_writes_curves(card, tmp_path):
    from formsim.cli import main
    out = tmp_path / "out"
    status = main(["stribeck", str(card), "--out", str(out), "--set", "stribeck.n_speeds=4",
                   "--set", "stribeck.pressure_rises_MPa=[10.0, 40.0]", "--set", "stribeck.lengths_mm=[5.0]",
                   "--set", "stribeck.n_table=12", "--set", "stribeck.profile_speeds_mm_s=[300.0]"])
    assert status == 0
    with open(out / "stribeck.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4 and {"speed_mm_s", "L", "mu_mean"} <= set(rows[0])
    summary = json.loads((out / "summary.json").read_text())
    assert 0.0 < summary["mu_inlet_floor"] < float(rows[-1]["mu_mean"]) < float(rows[0]["mu_mean"])
    assert float(rows[0]["speed_mm_s"]) == pytest.approx(1.0) and float(rows[-1]["speed_mm_s"]) == pytest.approx(1500.0)
    assert float(rows[-1]["mu_mean"]) < float(rows[0]["mu_mean"])
    for name in ("stribeck_pressure.csv", "stribeck_length.csv", "profiles.csv", "summary.json",
                 "fig_3_13_film_pressure.png", "fig_3_14_friction_stribeck.png", "fig_3_15_transitions.png"):
        assert (out / name).stat().st_size > 0


def test_cli_rejects_unknown_setting(card, tmp_path, capsys):
    from formsim.cli import main
    assert main(["stribeck", str(card), "--out", str(tmp_path), "--set", "stribeck.lenght_mm=3"]) == 2
    err = capsys.readouterr().err
    assert "lenght_mm" in err and len(err.strip().splitlines()) == 1


def test_newton_and_aitken_find_the_same_fixed_point(response):
    """Both phases of the solver (Aitken substitution, Newton fallback) converge to one state."""
    from formsim.lubrication import stribeck as st
    x = np.linspace(0.0, 10.0, 41)
    p_nom = 5.0 + 4.5 * x
    zeros = np.zeros(41)
    work, out = np.empty((4, 41)), np.empty(41)
    key = np.zeros(41, dtype=np.int64)
    from formsim.lubrication.reynolds import reynolds_1d_zones_kernel

    def G(p):
        _, h, _ = response.at(p_nom - p)
        reynolds_1d_zones_kernel(x, h, np.full(41, 600.0), zeros, np.array([ETA]), zeros,
                                 np.array([response.sq_mm]), np.ones(1), key, work, out)
        return np.clip(out, 0.0, p_nom), 0

    pa, ita, ra, _ = st._fixed_point(G, np.zeros(41), 1e-9, 5000, aitken_iter=5000)
    pn, itn, rn, _ = st._fixed_point(G, np.zeros(41), 1e-9, 100, aitken_iter=0)
    assert ra <= 1e-9 and rn <= 1e-9 and itn < 30
    assert np.allclose(pa, pn, atol=1e-8)


def test_starvation(response, tribo):
    """0.6 g/m^2 starves the whole contact (boundary friction only, as in the thesis' top-hat);
    a large amount is the flooded case; 2.0 g/m^2 (2.22 um) fills every pocket (the pockets need
    2.13 um at the 5 MPa inlet, 1.97 um at 50 MPa: no starvation, as in the thesis' top-hat);
    1.85 g/m^2 (2.06 um) starves the inlet and lubricates the thin-film end."""
    from formsim.lubrication.film import applied_film_mm
    flooded = solve_mixed(response, 600.0, ETA)
    low = solve_mixed(response, 600.0, ETA, h_applied_mm=applied_film_mm(tribo.lubricant, 0.6))
    mu_b, _, _ = response.at(low.p_nom_MPa)
    assert np.all(low.starved) and np.all(low.p_lub_MPa == 0.0)
    assert np.allclose(low.mu, mu_b)
    lots = solve_mixed(response, 600.0, ETA, h_applied_mm=applied_film_mm(tribo.lubricant, 50.0))
    assert not lots.starved.any() and np.allclose(lots.p_lub_MPa, flooded.p_lub_MPa)
    full = solve_mixed(response, 600.0, ETA, h_applied_mm=applied_film_mm(tribo.lubricant, 2.0))
    assert not full.starved.any() and np.allclose(full.p_lub_MPa, flooded.p_lub_MPa)
    mid = solve_mixed(response, 600.0, ETA, h_applied_mm=applied_film_mm(tribo.lubricant, 1.85))
    assert mid.starved[0] and not mid.starved[-1]
    assert low.mu_mean > mid.mu_mean > flooded.mu_mean


def test_default_card_reaches_the_thesis_stribeck_curve():
    """Hol (2013) Figure 3.15 (section 3.5.3): the test case (10 mm, 5 -> 50 MPa, 60 mPa s) goes
    from boundary friction of about 0.15 at low speed down to about 0.04; issue 22 asks the
    default (calibrated) card for <= 0.05 at the highest speed, 1500 mm/s. 0.15 is read to two
    digits from the figure: +-0.01 (twice the rounding)."""
    from pathlib import Path

    from formsim.friction import load_tribosystem
    from formsim.friction.boundary import evaluate

    card = Path(__file__).resolve().parents[1] / "models/tribosystems/dc06_n6130.toml"
    resp = boundary_response(load_tribosystem(card), 50.0, evaluate, n=30)
    slow, fast = (solve_mixed(resp, v, ETA) for v in (1.0, 1500.0))
    assert slow.converged and fast.converged
    assert slow.mu_mean == pytest.approx(0.15, abs=0.01)
    assert fast.mu_mean <= 0.05

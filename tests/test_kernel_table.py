"""Friction-table law against a naive bilinear reference, clamping counts, scenario wiring."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from formsim.friction.law import N_LUB, OUT_MU, OUT_REGIME, REGIME_BOUNDARY, friction_setup
from formsim.friction.table import FIELDS, FrictionTable
from formsim.friction.table_law import (C_EPS, C_LOOKUPS, C_P_HIGH, C_P_LOW, N_STATE, OUT_ALPHA,
                                        OUT_H, OUT_TAU_SOL, OUTPUTS, TABLE_COUNTERS, pack_table,
                                        stack_rows, table_law)
from formsim.lubrication.film import FilmTable, film_thickness
from tests.naive.kernel import bilinear

P_GRID = np.array([0.5, 1.0, 3.0, 10.0, 40.0])
E_GRID = np.array([0.0, 0.1, 0.3])


def synthetic_table(seed, p=P_GRID, e=E_GRID):
    rng = np.random.default_rng(seed)
    fields = {name: rng.uniform(0.0, 1.0, (p.size, e.size)) for name in FIELDS}
    return FrictionTable(pressure_MPa=p, strain=e, **fields)


#: heights uniform on [0, 1] mm: at a contact level s in [0, 1] mm the film is h = s / 2 and
#: its area fraction alpha_lub = s (eq. 3.9, 3.12), so the real contact area is 1 - s
UNIFORM = FilmTable.from_cdf(lambda z: z, 0.0, 1.0, n=5)


def run_kernel(params, p, eps, tool):
    n = p.size
    out = np.full((n, len(OUTPUTS)), np.nan)
    counters = np.zeros(len(TABLE_COUNTERS), dtype=np.int64)
    table_law(np.ascontiguousarray(p), np.ascontiguousarray(eps), np.zeros((n, 2)), np.zeros(n),
              np.ascontiguousarray(tool, dtype=np.int64), 1e-5, params, np.zeros((n, N_LUB)),
              np.zeros((n, N_STATE)), out, counters)
    return out, counters


points = st.lists(st.tuples(st.floats(0.0, 60.0), st.floats(0.0, 0.45), st.integers(-1, 1)),
                  min_size=1, max_size=30)


@settings(max_examples=60, deadline=None)
@given(points)
def test_bilinear_against_naive_with_clamp_counts(pts):
    tables = [synthetic_table(1), synthetic_table(2, p=P_GRID[:3] * 2.0, e=E_GRID[:2])]
    params = stack_rows([pack_table(t, UNIFORM) for t in tables])
    p = np.array([a for a, _, _ in pts])
    e = np.array([b for _, b, _ in pts])
    tool = np.array([c for _, _, c in pts])
    out, counters = run_kernel(params, p, e, tool)
    n_hi = n_lo = n_e = n_look = 0
    for i in range(p.size):
        if tool[i] < 0:
            assert np.all(out[i] == 0.0)
            continue
        t = tables[tool[i]]
        mu, cp, ce = bilinear(t.pressure_MPa, t.strain, t.mu, p[i], e[i])
        level, _, _ = bilinear(t.pressure_MPa, t.strain, t.s_mm, p[i], e[i])
        n_hi += cp and p[i] > t.pressure_MPa[-1]
        n_lo += cp and 0.0 < p[i] < t.pressure_MPa[0]
        n_e += ce
        n_look += p[i] > 0.0
        assert out[i, OUT_MU] == pytest.approx(mu, abs=1e-12)
        assert out[i, OUT_ALPHA] == pytest.approx(1.0 - level, abs=1e-12)
        assert out[i, OUT_H] == pytest.approx(0.5 * level, abs=1e-12)
        assert out[i, OUT_TAU_SOL] == pytest.approx(mu * p[i], abs=1e-10)
        assert out[i, OUT_REGIME] == REGIME_BOUNDARY
    assert counters[C_P_HIGH] == n_hi
    assert counters[C_P_LOW] == n_lo
    assert counters[C_EPS] == n_e
    assert counters[C_LOOKUPS] == n_look


def test_grid_nodes_are_reproduced_and_clamps_are_counted():
    t = synthetic_table(3)
    params = stack_rows([pack_table(t, UNIFORM)])
    pp, ee = np.meshgrid(P_GRID, E_GRID, indexing="ij")
    out, counters = run_kernel(params, pp.ravel(), ee.ravel(), np.zeros(pp.size))
    assert np.array_equal(out[:, OUT_MU], t.mu.ravel())
    assert counters[C_LOOKUPS] == pp.size and np.count_nonzero(counters) == 1
    # beyond every edge: the edge value, one count per point and direction
    out, counters = run_kernel(params, np.array([0.1, 100.0, 5.0, 5.0]), np.array([0.2, 0.2, -0.1, 0.9]),
                               np.zeros(4))
    assert out[0, OUT_MU] == pytest.approx(np.interp(0.2, E_GRID, t.mu[0]))
    assert out[1, OUT_MU] == pytest.approx(np.interp(0.2, E_GRID, t.mu[-1]))
    assert counters[C_P_HIGH] == 1 and counters[C_P_LOW] == 1
    assert counters[C_EPS] == 2 and counters[C_LOOKUPS] == 4


def test_scenario_table_setup_matches_the_boundary_table(root):
    """[friction] model = "table" builds (or reads) the tribosystem's table; the kernel agrees
    with FrictionTable.interpolate (scipy) inside the grid; per-tool cards are honoured."""
    from formsim.config import load_card
    from formsim.config.scenario import ScenarioCard
    from formsim.friction.table_law import load_tables

    n6130 = "../models/tribosystems/dc06_n6130.toml"
    pls = "../models/tribosystems/dc06_pls100t.toml"
    card = load_card(root / "scenarios/tophat.toml", ScenarioCard,
                     ['friction.model="table"', f'friction.tribosystem="{n6130}"',
                      f'tools.die.tribosystem="{pls}"'])
    setup = friction_setup("table", card, card.tool_list())
    assert setup.name == "table"
    assert setup.info["tables"]["die"]["tribosystem"] == "dc06_pls100t.toml"
    assert setup.info["tables"]["punch"]["tribosystem"] == "dc06_n6130.toml"
    (tribo,), (table,) = load_tables([card.friction.tribosystem])
    rng = np.random.default_rng(0)
    p = rng.uniform(0.5, 90.0, 50)
    e = rng.uniform(0.0, 0.4, 50)
    out, counters = run_kernel(setup.params, p, e, np.zeros(50))
    assert np.allclose(out[:, OUT_MU], table.interpolate("mu", p, e), atol=1e-12)
    level = table.interpolate("s_mm", p, e)
    assert np.allclose(out[:, OUT_H], film_thickness(tribo.film, level, 0.0)[0], atol=1e-15)
    assert np.allclose(out[:, OUT_ALPHA], [tribo.grid.alpha(s) for s in level], atol=1e-12)
    assert counters[C_LOOKUPS] == 50 and np.count_nonzero(counters) == 1
    assert 0.1 < out[:, OUT_MU].min() and out[:, OUT_MU].max() < 0.25


def test_clamp_warnings():
    """Clamps above the pressure grid or outside the strain grid always warn; low-pressure
    clamps (friction of the lowest tabulated pressure at contact-zone edges) only above 5 % of
    the table lookups."""
    from formsim.post.health import BOUNDS, warnings as _warnings

    def warnings(**counters):
        base = {"table_pressure_clamps": 0, "table_strain_clamps": 0, "p_lub_capped": 0,
                "table_low_pressure_clamps": 0, "table_lookups": 10000}
        s = {"energy_error": 0.0, "max_kinetic_to_internal": 0.0,
             "max_penetration_to_thickness": 0.0, "added_mass_fraction": 0.0,
             "status": "complete", "counters": {**base, **counters}, "friction_model": "table",
             "max_p_lub_MPa": 0.0, "unstarved_fraction": 0.0}
        return _warnings(s)

    assert BOUNDS["table_low_pressure_fraction"] == 0.05
    assert warnings() == []
    assert warnings(table_low_pressure_clamps=500) == []
    (w,) = warnings(table_low_pressure_clamps=501)
    assert "table_low_pressure_clamps = 501 of 10000" in w
    for key in ("table_pressure_clamps", "table_strain_clamps", "p_lub_capped"):
        (w,) = warnings(**{key: 1})
        assert f"{key} = 1 of 10000" in w


def forming_row(card: str):
    """The forming-run row of a tribosystem card (table on TABLE_PRESSURES_MPA x TABLE_STRAINS)."""
    from pathlib import Path

    from formsim.friction.table_law import load_tables

    root = Path(__file__).resolve().parents[1]
    (tribo,), (table,) = load_tables([str(root / "models/tribosystems" / card)])
    return tribo, table, stack_rows([pack_table(table, tribo.film)])


@pytest.fixture(scope="module")
def card_row():
    """The forming-run row of the default DC06 card (dc06_n6130.toml, calibrated in issue 22)."""
    return forming_row("dc06_n6130.toml")


@pytest.fixture(scope="module")
def johnson_row():
    """The forming-run row of the DC06 card the monotone-film tests were written for, the card
    before the issue-22 calibration (Johnson sheet, Ssk -1.5, Sku 5.5). The calibrated default's
    plateau-valley sheet does not have these properties: once the plateau is flattened the
    remaining pockets are the deep valleys, so its mean pocket depth rises again with strain
    (83 MPa: 1.004 -> 1.009 um from strain 0 to 0.125; up to +0.34 um between table strains)
    and its film function is 0 below the deepest valleys (docs/calibration.md)."""
    return forming_row("dc06_n6130_uncalibrated.toml")


def film_at(params, p, e):
    out, _ = run_kernel(params, np.atleast_1d(np.asarray(p, dtype=float)),
                        np.atleast_1d(np.asarray(e, dtype=float)), np.zeros(np.size(p)))
    return out[:, OUT_H]


@settings(max_examples=200, deadline=None)
@given(p=st.floats(0.2, 250.0), dp=st.floats(0.0, 100.0), e=st.floats(0.0, 0.5),
       de=st.floats(0.0, 0.2))
def test_film_falls_with_pressure_and_strain(johnson_row, p, dp, e, de):
    """Issue 14 item 3: the film of the forming runs, h at the contact level interpolated in
    (p, eps), never rises with pressure or strain over the table (0.2-250 MPa, 0-0.5). Below
    0.2 MPa scheme 2.3's first Euler step from a real contact area under 0.15 % overshoots
    (dalpha/deps ~ 1/alpha) and the contact level rises by up to 4.5 nm with pressure there."""
    _, _, row = johnson_row
    p2, e2 = min(p + dp, 250.0), min(e + de, 0.5)
    h = film_at(row, [p, p2, p], [e, e, e2])
    assert h[1] <= h[0] + 1e-12 and h[2] <= h[0] + 1e-12


def test_film_function_of_the_sheet_card_is_monotone(johnson_row):
    """The pockets' mean depth (eq. 3.9) of the sheet card's phi(z) rises with the contact level
    over the whole height range: h(p, eps) is monotone wherever the contact level is."""
    tribo, _, _ = johnson_row
    s = np.linspace(tribo.film.z0, tribo.film.z_max, 20001)
    assert np.all(np.diff(film_thickness(tribo.film, s, 0.0)[0]) > 0.0)


def test_sheet_card_film_brackets_the_thesis_starvation(card_row):
    """Hol (2013) section 5.2: 0.6 g/m^2 of N6130 starves the top-hat everywhere, 2.0 g/m^2
    nowhere (0.667 and 2.222 um of film at 0.9 g/cm^3): over the top-hat states (5-150 MPa,
    strain 0-0.15) the sheet card's pocket film lies between the two."""
    _, _, row = card_row
    pp, ee = np.meshgrid(np.geomspace(5.0, 150.0, 40), np.linspace(0.0, 0.15, 16), indexing="ij")
    h = film_at(row, pp.ravel(), ee.ravel())
    assert 0.6 / 0.9e3 < h.min() and h.max() < 2.0 / 0.9e3

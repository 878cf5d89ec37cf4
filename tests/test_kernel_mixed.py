"""Mixed-lubrication law with its 1D Reynolds stage (scheme 3.1): steady state of the thesis' 1D
contact against formsim.lubrication.stribeck.solve_mixed, starvation = the table law, p_lub cap
and count, zones against the public Reynolds solver."""
from pathlib import Path

import numpy as np
import pytest

from formsim.friction.law import OUT_MU, REGIME_MIXED, REGIME_STARVED, FrictionSetup, FrictionSurface
from formsim.friction.mixed_law import S_H, S_LEVEL, mixed_friction
from formsim.friction.table_law import N_STATE as N_TABLE_STATE
from formsim.friction.table_law import OUTPUTS as TABLE_OUTPUTS
from formsim.friction.table_law import (H_FLATTEN, TABLE_COUNTERS, load_tables, pack_table,
                                        stack_rows, table_law)
from formsim.lubrication.stage import SP_SQ, stage_params
from formsim.lubrication.film import film_thickness
from formsim.lubrication.flow_factors import composite_sq_mm
from formsim.lubrication.reynolds import solve_reynolds_1d
from formsim.lubrication.stribeck import BoundaryResponse, solve_mixed
from tests.naive.kernel import scheme_3_1

ETA = 60e-9            # MPa s, Hol (2013) Table 3.1
N = 41                 # nodes along the 10 mm contact (40 elements, as solve_mixed's default)


ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def tribo_table():
    """The card the kernel's steady-state checks were written for, the DC06 card before the
    issue-22 calibration: on the calibrated default the kernel's fixed point at 300 / 600 mm/s
    (60 mPa s) ends 2.6-3.5 MPa from solve_mixed's (docs/calibration.md)."""
    (tribo,), (table,) = load_tables([str(ROOT / "models/tribosystems/dc06_n6130_uncalibrated.toml")])
    return tribo, table


@pytest.fixture(scope="module")
def response(tribo_table):
    """The same boundary model as the kernel's table, at strain 0, for solve_mixed."""
    tribo, t = tribo_table
    return BoundaryResponse(p_MPa=t.pressure_MPa, mu=t.mu[:, 0], s_mm=t.s_mm[:, 0],
                            alpha=t.alpha[:, 0], film=tribo.film,
                            sq_mm=composite_sq_mm(tribo.plough_sheet_mm, tribo.plough_tool_mm),
                            sa_mm=1e-3)


class Line:
    """The 1D test case of Hol (2013) section 3.5.3 as inputs of the mixed law and its stage
    (tool at rest)."""

    def __init__(self, tribo_table, sq, speed, h_applied=1.0, relaxation=0.3, every=1, n=N,
                 tools=1, table=None, film=None, h0=None):
        tribo, tab = tribo_table if tribo_table is not None else (None, table)
        film = film if film is not None else tribo.film
        self.x = np.linspace(0.0, 10.0, n)
        self.p_nom = 5.0 + 45.0 * self.x / 10.0
        self.eps = np.zeros(n)
        self.v = np.full(n, speed)
        self.tool = np.zeros(n, dtype=np.int64)
        row = stage_params(ETA, sq, h_applied, relaxation=relaxation)
        self.setup = mixed_friction([tab] * tools, [film] * tools, [row] * tools, every=every)
        self.surface = FrictionSurface(self.setup, self.x)
        self.state = self.surface.state
        self.state[:, S_H] = tab.pocket_depth_mm[0, 0] if h0 is None else h0

    @property
    def params(self):
        return self.setup.params

    def step(self, calls=1):
        self.surface.step(self.p_nom, self.eps, self.v, self.tool, 1e-5, calls)
        return self

    def __getitem__(self, key):
        """Output columns by name: line["p_lub"] (all points), line["mu", i] (point i)."""
        name, *index = key if isinstance(key, tuple) else (key,)
        values = self.surface.output(name)
        values = values / 1e3 if name == "h" else values       # the law writes h in um
        return values[index[0]] if index else values

    def counter(self, name):
        return self.surface.counter(name)


@pytest.mark.parametrize("speed", [300.0, 600.0])
def test_steady_state_reproduces_solve_mixed(tribo_table, response, speed):
    tribo, table = tribo_table
    ref = solve_mixed(response, speed, ETA, n_elements=N - 1, tol=1e-8)
    assert ref.converged and ref.lift > 0.05
    line = Line(tribo_table, response.sq_mm, speed)
    line.step(1500)
    before = line["p_lub"].copy()
    out = line.step()
    assert np.abs(out["p_lub"] - before).max() < 1e-9 * 50.0          # steady
    assert np.abs(out["p_lub"] - ref.p_lub_MPa).max() < 1e-5 * 50.0
    assert np.abs(out["mu"] - ref.mu).max() < 1e-6
    assert np.abs(out["h"] - ref.h_mm).max() < 1e-9
    assert np.abs(out["tau_lub"] - ref.tau_lub_MPa).max() < 1e-6
    assert np.all(out["regime"][1:-1] == REGIME_MIXED)
    # scheme 3.1 at every node from the kernel's own p_lub and tau_lub; the real contact area
    # at the interpolated contact level from the boundary model's height grid (eq. 2.21: phi
    # linear in a cell of the 4001-point grid there, F linear in the film table: 1e-6 apart)
    p_sol = ref.p_nom_MPa - out["p_lub"]
    mu_b = np.interp(p_sol, table.pressure_MPa, table.mu[:, 0])
    level = np.interp(p_sol, table.pressure_MPa, table.s_mm[:, 0])
    for i in range(N):
        alpha = tribo.grid.alpha(level[i])
        assert out["alpha", i] == pytest.approx(alpha, abs=1e-6)
        _, tau_sol, _, mu = scheme_3_1(line.p_nom[i], out["p_lub", i], mu_b[i], alpha,
                                       out["tau_lub", i])
        assert out["tau_sol", i] == pytest.approx(tau_sol, rel=1e-9, abs=1e-12)
        assert out["mu", i] == pytest.approx(mu, rel=1e-9, abs=1e-6 * out["tau_lub", i] / line.p_nom[i])


def test_starved_at_0_6_g_m2_is_exactly_the_table(tribo_table, response):
    """0.6 g/m^2 of N6130 (0.667 um) is less than the film every pocket needs (>= 1.9 um):
    starved everywhere, no lubricant pressure, friction = the boundary table (Hol 2013 5.2.2)."""
    from formsim.config import load_card
    from formsim.config.lubricant import LubricantCard

    tribo, table = tribo_table
    lub = load_card(ROOT / "models/lubricants/n6130.toml", LubricantCard).lubricant
    h_applied = lub.film_thickness_mm(0.6)
    line = Line(tribo_table, response.sq_mm, 300.0, h_applied=h_applied)
    out = line.step(50)
    dry = FrictionSurface(FrictionSetup(table_law, stack_rows([pack_table(table, tribo.film)]),
                                        np.zeros(N_TABLE_STATE), TABLE_OUTPUTS, "table", {},
                                        TABLE_COUNTERS), line.x)
    ref = dry.step(line.p_nom, line.eps, line.v, line.tool, 1e-5)
    assert np.all(out["p_lub"] == 0.0) and np.all(out["tau_lub"] == 0.0)
    assert np.all(out["regime"] == REGIME_STARVED)
    assert np.array_equal(out["mu"], ref[:, OUT_MU])
    starved = solve_mixed(response, 300.0, ETA, n_elements=N - 1, h_applied_mm=h_applied)
    assert np.all(starved.starved) and starved.p_lub_MPa.max() == 0.0
    assert np.allclose(out["mu"], starved.mu, atol=1e-12)


def test_p_lub_is_capped_at_p_nom_and_counted(tribo_table, response):
    """One plain-substitution call on a wedge film at a tiny nominal pressure: the Reynolds
    pressure (the public solver, zone ends p = 0) exceeds p_nom, p_lub = p_nom, one count each."""
    tribo, table = tribo_table
    line = Line(tribo_table, response.sq_mm, 500.0, relaxation=1.0)
    line.p_nom[:] = 0.2
    h = np.linspace(2.0e-3, 1.0e-3, N)
    line.state[:, S_H] = h
    out = line.step()
    G = solve_reynolds_1d(line.x, h, 500.0, 0.0, ETA, sq=response.sq_mm, gamma=1.0)
    capped = G > 0.2
    assert capped.sum() > 10
    assert line.counter("p_lub_capped") == capped.sum()
    assert np.allclose(out["p_lub", capped], 0.2)
    assert np.allclose(out["p_lub"][~capped], np.clip(G[~capped], 0.0, None), atol=1e-12)


def test_zones_split_at_gaps_and_tool_changes(tribo_table, response):
    """Zones of one tool separated by a node without contact and a change of tool: p_lub of
    each zone is the Reynolds solution on that zone alone with p = 0 at its ends."""
    tribo, table = tribo_table
    line = Line(tribo_table, response.sq_mm, 300.0, relaxation=1.0, tools=2)
    line.tool[15] = -1
    line.tool[28:] = 1
    h = np.linspace(2.0e-3, 1.5e-3, N)
    line.state[:, S_H] = h
    out = line.step()
    for a, b in ((0, 14), (16, 27), (28, N - 1)):
        G = solve_reynolds_1d(line.x[a:b + 1], h[a:b + 1], 300.0, 0.0, ETA, sq=response.sq_mm,
                              gamma=1.0)
        assert np.allclose(out["p_lub"][a:b + 1], np.clip(G, 0.0, line.p_nom[a:b + 1]), atol=1e-12)
    assert out["p_lub", 15] == 0.0 and out["mu", 15] == 0.0


def test_reynolds_every_n_calls_holds_p_lub(tribo_table, response):
    tribo, table = tribo_table
    line = Line(tribo_table, response.sq_mm, 300.0, every=4, relaxation=0.3)
    history = [line.step()["p_lub"].copy() for _ in range(9)]
    for k in range(1, 9):
        held = k % 4 != 0
        assert np.array_equal(history[k], history[k - 1]) == held
    full = Line(tribo_table, response.sq_mm, 300.0, every=4, relaxation=0.3)
    full.step(4 * 600)
    ref = solve_mixed(response, 300.0, ETA, n_elements=N - 1, tol=1e-8)
    assert np.abs(full["p_lub"] - ref.p_lub_MPa).max() < 1e-5 * 50.0


def test_flattening_reversible_or_irreversible(tribo_table, response):
    """A point loaded to 80 MPa, then to 10 MPa, then out of contact. Reversible (the thesis'
    tables): its film is the table's film at the current load each time. Irreversible: it keeps
    the lowest contact level it reached, the film of 80 MPa (Hol 2013 chapter 6)."""
    tribo, table = tribo_table
    level = {p: np.interp(p, table.pressure_MPa, table.s_mm[:, 0]) for p in (0.0, 10.0, 80.0)}
    film = {p: film_thickness(tribo.film, level[p], 0.0) for p in level}
    assert film[80.0][0] < film[10.0][0] < film[0.0][0]
    for irreversible in (False, True):
        line = Line(tribo_table, response.sq_mm, 300.0, h_applied=1e-6)     # starved: p_lub = 0
        line.params[:, H_FLATTEN] = 1.0 if irreversible else 0.0
        line.state[:, S_LEVEL] = tribo.film.z_max
        seen = []
        for p, tool in ((80.0, 0), (10.0, 0), (0.0, -1)):
            line.p_nom[:] = p
            line.tool[:] = tool
            out = line.step()
            seen.append((out["h", 5], line.state[5, S_H]))
        for (h_out, h_state), p in zip(seen, (80.0, 10.0, 0.0)):
            ref = film[80.0 if irreversible else p][0]
            assert h_state == pytest.approx(ref, rel=1e-12)
            if p > 0.0:
                assert h_out == pytest.approx(ref, rel=1e-12)


def test_flow_factors_are_off_in_forming_runs_by_default(root):
    """Hol (2013) section 5.1: Phi_p = I, Phi_s = 0 in the forming simulations (Sq = 0 in the
    packed header: the smooth Reynolds equation); [friction] flow_factors = true: composite Sq."""
    from formsim.config import load_card
    from formsim.config.scenario import ScenarioCard
    from formsim.friction.law import friction_setup

    (tribo,), _ = load_tables([str(root / "models/tribosystems/dc06_n6130.toml")])
    sq = composite_sq_mm(tribo.plough_sheet_mm, tribo.plough_tool_mm)
    card = load_card(root / "scenarios/tophat.toml", ScenarioCard)
    default = friction_setup("mixed", card, card.tool_list())
    card_on = load_card(root / "scenarios/tophat.toml", ScenarioCard, ["friction.flow_factors=true"])
    on = friction_setup("mixed", card_on, card_on.tool_list())
    assert np.all(default.stage.params[:, SP_SQ] == 0.0) and default.info["flow_factors"] is False
    assert np.allclose(on.stage.params[:, SP_SQ], sq, rtol=1e-15) and 1.8e-3 < sq < 2.0e-3


def closing_line():
    """Heights uniform on [0, 2] um (h = s / 2, alpha_lub = s / 2 um exactly) and a contact level
    falling linearly from the top at p = 0 to the bottom at 40 MPa: the film closes (alpha = 1,
    h = 0) from 40 MPa on. 41 points over 10 mm at 30 MPa (film 0.25 um), the point at 5 mm at
    45 MPa: closed at the previous step (h = 0)."""
    from formsim.friction.table import FIELDS, FrictionTable
    from formsim.lubrication.film import FilmTable

    p, e = np.array([0.0, 40.0, 100.0]), np.array([0.0, 1.0])
    fields = {name: np.zeros((3, 2)) for name in FIELDS}
    fields["mu"][:] = 0.1
    fields["s_mm"][0] = 2e-3
    table = FrictionTable(pressure_MPa=p, strain=e, **fields)
    film = FilmTable.from_cdf(lambda z: z / 2e-3, 0.0, 2e-3, n=5)
    line = Line(None, 0.0, 0.5, relaxation=1.0, table=table, film=film, h0=0.25e-3)
    line.p_nom = np.full(N, 30.0)
    line.p_nom[20] = 45.0
    line.state[20, S_H] = 0.0
    return line


def test_closed_film_is_a_barrier_and_reopens_under_lubricant_pressure():
    """Issue 14 item 2. The closed point at 5 mm blocks the flow: the sheet drags the lubricant
    against it, p = 6 eta v (x - x0) / h^2 upstream (the Reynolds solution with no flux at the
    barrier; as a zone end with p = 0 it would leave the uniform film without any pressure);
    downstream the suction side is clipped to 0. The closed point takes half its upstream
    neighbour's pressure, its asperities carry 45 - p_lub < 40 MPa and its film reopens."""
    line = closing_line()
    out = line.step()
    slope = 6 * ETA * 0.5 / 0.25e-3 ** 2
    assert np.allclose(out["p_lub"][:20], slope * line.x[:20], rtol=1e-9)
    assert out["p_lub", 19] > 10.0
    assert np.all(out["p_lub"][21:] == 0.0)
    p_c = 0.5 * out["p_lub", 19]
    assert out["p_lub", 20] == pytest.approx(p_c, rel=1e-12)
    assert out["regime", 20] == REGIME_MIXED and out["tau_lub", 20] == 0.0
    reopened = 0.5 * 2e-3 * (1.0 - (45.0 - p_c) / 40.0)          # h = s / 2 at p_sol
    assert line.state[20, S_H] == pytest.approx(reopened, rel=1e-9) and reopened > 0.0
    assert np.isfinite(line.surface.out).all()
    assert line.counter("lubricated_nodes") == N - 1

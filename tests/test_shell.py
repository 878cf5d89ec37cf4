"""The 3D shell solver against closed-form solutions (issue 26 item 3).

The cases live in :mod:`formsim.solver.shell.verification`; every reference is analytic:
plane-stress Hooke resultants of the patch tests, the Navier series of the simply supported
plate, the elastica of a cantilever rolled into a ring by an end moment, the fully plastic
moment, the capstan relation T_out / T_in = exp(mu theta). The cases are small, so they run
on one numba thread (thread start-up costs more than these elements on a shared machine).
"""
import math

import numba
import numpy as np
import pytest

from formsim.config import ConfigError
from formsim.friction.coulomb_law import constant_friction
from formsim.solver.shell import element, mesh, verification
from formsim.solver.shell.driver import ShellProblem, ShellSimulation


@pytest.fixture(autouse=True, scope="module")
def one_thread():
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(before)


def test_membrane_patch_constant_strain_on_a_distorted_patch():
    # the resultants differ from the small-strain Hooke values by O(strain) = 2e-5 (current
    # against initial configuration); the interior node is in equilibrium to round-off
    err, residual = verification.membrane_patch()
    assert err < 1e-4
    assert residual < 1e-6


def test_bending_patch_constant_curvature_on_a_distorted_patch():
    err, residual = verification.bending_patch()
    assert err < 1e-6
    assert residual < 1e-5


def test_navier_series_converges_to_the_tabulated_coefficient():
    # Timoshenko & Woinowsky-Krieger Table 8: w_max = 0.00406 q a^4 / D (nu = 0.3)
    assert verification.navier_deflection(1.0, 1.0, 1.0, 0.5, 0.5) == pytest.approx(0.00406, rel=1e-3)


def test_simply_supported_plate_centre_deflection_within_0_1_percent():
    """Quarter model, 4 x 4 elements, t / a = 0.01: Kirchhoff (Navier) within 0.1 % (measured
    0.02 %; the element's transverse shear adds (t / a)^2-order flexibility)."""
    case, err = verification.plate(4)
    assert err < 1e-3, (case.value, case.reference)


def test_cantilever_rolled_into_a_ring_by_an_end_moment():
    """M = 2 pi EI / L: the tip returns to the root after a full turn (2 pi rotation),
    position within 0.5 % of L and rotation within 0.5 % (measured 0.13 % both); the energy
    balance of the damped run closes to 1e-6."""
    pos, rot, energy_error = verification.ring(1.0)
    assert pos.passed, pos.value
    assert rot.passed, (rot.value, rot.reference)
    assert abs(energy_error) < 1e-6


def test_plastic_hinge_moment_is_the_gauss_share_of_the_plastic_moment():
    case, m = verification.plastic_hinge(11)
    assert case.passed, (case.value, case.reference)
    assert np.all(np.abs(np.abs(m) - case.reference) < 0.01)


def test_capstan_relation_with_the_coulomb_law():
    """Strip over a 90-degree drum, mu = 0.2: T_out / T_in = exp(mu pi / 2) within 3 %
    (measured 0.5 %); the points slide at the pull speed; the energy balance (friction,
    contact, dashpots, loads, prescribed motion) closes within 1 %."""
    case, speed, energy_error = verification.capstan(0.2)
    assert case.passed, (case.value, case.reference)
    assert speed == pytest.approx(2000.0, rel=0.02)
    assert abs(energy_error) < 0.01


def test_a_law_with_a_lubrication_stage_is_refused_in_3d():
    import dataclasses

    fr = dataclasses.replace(constant_friction([0.1]), lubricated=True, name="mixed")
    msh = mesh.rectangle(0.0, 1.0, 0.0, 1.0, 1, 1)
    with pytest.raises(ValueError, match="not available in 3D"):
        ShellSimulation(ShellProblem(msh, 1.0, verification.von_mises_material(), 3, [], fr))


def test_a_mixed_top_hat_card_is_refused_in_one_line():
    import dataclasses
    from pathlib import Path

    from formsim.config import load_card
    from formsim.config.scenario import ScenarioCard
    from formsim.problems.tophat_3d import build_tophat_3d

    path = Path(__file__).resolve().parents[1] / "scenarios" / "tophat.toml"
    card = load_card(path, ScenarioCard)
    card = dataclasses.replace(card, friction=dataclasses.replace(card.friction, model="mixed"))
    with pytest.raises(ConfigError) as err:
        build_tophat_3d(card, card_path=path)
    assert "\n" not in str(err.value) and "3D" in str(err.value)


def test_rigid_rotation_leaves_the_patch_stress_free():
    """A rigid rotation of 60 degrees about a skew axis: no stress (co-rotational frame)."""
    mat = verification.von_mises_material(5000.0)
    msh = verification.patch()
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    th = math.radians(60.0)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * K @ K
    f, el = verification._one_update(msh, msh.x @ R.T, msh.d @ R.T, mat)
    assert np.abs(el[:, element.EL_N:element.EL_N + 3]).max() < 1e-8
    assert np.abs(f).max() < 1e-8


@pytest.mark.slow
def test_capstan_with_the_table_law_is_the_coulomb_result_at_constant_mu():
    """The friction table through the shell driver (per point, per face): a table of constant
    mu = 0.2 reproduces the Coulomb law's capstan exactly, and its lookups are counted."""
    from formsim.friction.table import FIELDS, FrictionTable
    from formsim.friction.table_law import (C_LOOKUPS, N_STATE, OUTPUTS, TABLE_COUNTERS,
                                            pack_table, stack_rows, table_law)
    from formsim.friction.law import FrictionSetup
    from formsim.lubrication.film import FilmTable

    p, e = np.array([0.01, 1.0, 100.0]), np.array([0.0, 0.5])
    fields = {name: np.full((3, 2), 0.5) for name in FIELDS}
    fields["mu"] = np.full((3, 2), 0.2)
    table = FrictionTable(pressure_MPa=p, strain=e, **fields)
    film = FilmTable.from_cdf(lambda z: z, 0.0, 1.0, n=5)
    setup = FrictionSetup(table_law, stack_rows([pack_table(table, film)]), np.zeros(N_STATE),
                          OUTPUTS, "table", {}, TABLE_COUNTERS)
    coulomb, _, _ = verification.capstan(0.2)
    case, speed, energy_error, sim = verification.capstan(0.2, friction=setup,
                                                          return_simulation=True)
    assert case.value == pytest.approx(coulomb.value, rel=1e-12)
    assert sim.counters()[TABLE_COUNTERS[C_LOOKUPS]] > 0
    assert abs(energy_error) < 0.01


@pytest.mark.slow
def test_plane_strain_limit_reproduces_the_strip_top_hat_force():
    """Issue 26 item 4: the 3D strip with the width displacement held at both edges, on the
    strip's element length (1.25 mm, one element across the 25 mm width), gives the strip
    solver's steady top-hat force within 1 % (Coulomb 0.155, 10 kN; measured -0.03 %: 5455.3
    against 5456.9 N, `python tools/shell_plane_strain.py`). About 3 minutes on one thread of
    an unloaded core (640 s on the loaded 2-core machine)."""
    from pathlib import Path

    from formsim.config import load_card
    from formsim.config.scenario import ScenarioCard, ShellCard
    from formsim.problems import tophat_3d
    from formsim.problems.base import steady_measures
    from formsim.problems.tophat_strip import build_tophat

    path = Path(__file__).resolve().parents[1] / "scenarios" / "tophat.toml"
    card = load_card(path, ScenarioCard)
    assert card.friction.model == "coulomb" and card.friction.mu == 0.155
    assert card.process.blankholder_force_kN == 10.0
    run = build_tophat(card, path)
    disp, force = [], []
    while True:
        run.sim.update_time_step()
        run.sim.reset_monitor()
        status = run.sim.run(run.chunk_steps(card.sheet.element_length_mm))
        travel, f = run.progress(run.history_row())
        disp.append(travel)
        force.append(f)
        if status != 0:
            break
    strip = steady_measures(np.array(disp), np.array(force), card.process.stroke_mm)[
        "steady_punch_force_N"]
    shell = tophat_3d.build_tophat_3d(card, ShellCard(model="plane_strain", width_elements=1,
                                                     contact_points_v=1), path)
    assert tophat_3d.advance(shell) == "complete"
    s = tophat_3d.summary(shell)
    assert s["steady_punch_force_N"] == pytest.approx(strip, rel=0.01)
    assert abs(s["energy_error"]) < 0.01
    assert s["max_kinetic_to_internal"] < 0.05
    assert s["max_penetration_to_thickness"] < 0.02

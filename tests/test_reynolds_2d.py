"""2D averaged Reynolds on P1 triangles (Hol 2013 section 3.5.1, 2D fluid flow, Fig. 3.8-3.10)."""
import numpy as np
import pytest

from formsim.lubrication.reynolds import (boundary_nodes, forces_1d, forces_2d, rectangle_mesh,
                                          solve_reynolds_1d, solve_reynolds_2d)

L, W, H0_MM, DH, V, W_SQ, ETA = 10.0, 5.0, 2.0, 2.0, 10.0, 10.0, 0.06e-6   # Table 3.1


def slider(n, m=None, dirichlet="all", sq=0.0, gamma=None, pattern="union"):
    pts, tri = rectangle_mesh(L, W, n, m or n, pattern)
    h = H0_MM + DH * (1 - pts[:, 0] / L)
    ends = np.flatnonzero(np.isclose(pts[:, 0], 0) | np.isclose(pts[:, 0], L))
    p = solve_reynolds_2d(pts, tri, h, (V, 0.0), (0.0, 0.0), ETA, sq=sq, gamma=gamma,
                          dirichlet=None if dirichlet == "all" else ends)
    return pts, tri, p, forces_2d(pts, tri, h, (V, 0.0), (0.0, 0.0), ETA, p)


def squeeze(n, pattern="union"):
    pts, tri = rectangle_mesh(L, W, n, n, pattern)
    p = solve_reynolds_2d(pts, tri, DH, (0.0, 0.0), (0.0, 0.0), ETA, dhdt=-W_SQ)
    return pts, tri, p, forces_2d(pts, tri, DH, (0.0, 0.0), (0.0, 0.0), ETA, p)


@pytest.fixture(scope="module")
def references():
    """100 x 100 references of each mesh pattern (the thesis' reference density, Fig. 3.10)."""
    return {(case, pattern): run(100, pattern=pattern)[3] for pattern in ("union", "crossed")
            for case, run in (("slider", slider), ("squeeze", squeeze))}


def rel(a, b):
    return abs(a - b) / abs(b)


@pytest.mark.parametrize("pattern", ["union", "crossed"])
@pytest.mark.parametrize("n", [20, 40])
def test_side_leakage_squeeze_converges(references, n, pattern):
    f = squeeze(n, pattern)[3]
    ref = references["squeeze", pattern]
    assert rel(f.normal, ref.normal) < 0.01
    assert rel(f.shear_norm_lower, ref.shear_norm_lower) < 0.01


@pytest.mark.parametrize("pattern", ["union", "crossed"])
@pytest.mark.parametrize("n", [20, 40])
def test_side_leakage_slider_shear_converges(references, n, pattern):
    f = slider(n, pattern=pattern)[3]
    assert rel(f.shear_norm_lower, references["slider", pattern].shear_norm_lower) < 0.01


@pytest.mark.parametrize("n, pattern", [(20, "crossed"), (40, "crossed"), (24, "union"), (40, "union")])
def test_side_leakage_slider_load_converges(references, n, pattern):
    """F_Z within 1 % of the 100 x 100 reference of the same pattern. Crossed: 0.55 % at
    20 x 20 (841 nodes). Union jack: 1.04 % low at 20 x 20 (441 nodes; the P1 interpolant
    under-integrates the pressure hill), below 1 % from 22 x 22 on (0.86 % at 22, 0.23 % at 40)."""
    assert rel(slider(n, pattern=pattern)[3].normal, references["slider", pattern].normal) < 0.01


def test_union_jack_20_misses_by_its_p1_error(references):
    """The documented union-jack miss, kept honest: 1.0-1.1 % at 20 x 20, about twice the
    crossed mesh's error (which has 1.9 times the nodes)."""
    e_union = rel(slider(20)[3].normal, references["slider", "union"].normal)
    e_crossed = rel(slider(20, pattern="crossed")[3].normal, references["slider", "crossed"].normal)
    assert 0.010 < e_union < 0.011
    assert 1.6 < e_union / e_crossed < 2.2


@pytest.mark.parametrize("pattern", ["union", "crossed"])
def test_side_leakage_quadratic_convergence(references, pattern):
    ns = np.array([10, 20, 40])
    for case, run in (("slider", slider), ("squeeze", squeeze)):
        errs = [rel(run(n, pattern=pattern)[3].normal, references[case, pattern].normal) for n in ns]
        assert np.polyfit(np.log(ns), np.log(errs), 1)[0] == pytest.approx(-2.0, abs=0.25)


def test_side_leakage_lowers_load():
    assert slider(20)[3].normal < slider(20, dirichlet="ends")[3].normal


def test_squeeze_is_symmetric():
    pts, tri, p, _ = squeeze(20)
    grid = p.reshape(21, 21)
    assert np.allclose(grid, grid[::-1, :], rtol=1e-12, atol=1e-15)
    assert np.allclose(grid, grid[:, ::-1], rtol=1e-12, atol=1e-15)
    assert np.unravel_index(np.argmax(grid), grid.shape) == (10, 10)


def test_slider_symmetric_across_width_and_zero_on_boundary():
    pts, tri, p, f = slider(20)
    grid = p.reshape(21, 21)
    assert np.allclose(grid, grid[::-1, :], rtol=1e-12, atol=1e-15)
    assert np.all(p[boundary_nodes(tri)] == 0.0)
    assert f.shear_lower[1] == pytest.approx(0.0, abs=1e-9 * abs(f.shear_lower[0]))


def test_without_side_leakage_matches_hamrock():
    """Natural boundary conditions on y = 0, w (the thesis' 20 x 10 mesh): 1D flow."""
    pts, tri, p, f = slider(20, 10, dirichlet="ends")
    H0 = H0_MM / DH
    load = (6 * np.log((H0 + 1) / H0) - 12 / (1 + 2 * H0)) * ETA * V * L ** 2 / DH ** 2 * W
    fx1 = (4 * np.log(H0 / (H0 + 1)) + 6 / (1 + 2 * H0)) * ETA * V * L / DH * W
    assert rel(f.normal, load) < 0.01
    assert rel(f.shear_lower[0], fx1) < 0.01
    grid = p.reshape(11, 21)
    assert np.allclose(grid, grid[0], rtol=1e-10)


def test_rough_without_side_leakage_matches_1d():
    """Flow factors along x (gamma) in 2D agree with the 1D solver for a y-uniform film."""
    sq, gamma = 0.8, 1 / 6
    pts, tri, p2, f2 = slider(80, 4, dirichlet="ends", sq=sq, gamma=gamma)
    x = np.linspace(0, L, 81)
    h = H0_MM + DH * (1 - x / L)
    f1 = forces_1d(x, h, V, 0.0, ETA, solve_reynolds_1d(x, h, V, 0.0, ETA, sq=sq, gamma=gamma))
    assert rel(f2.normal / W, f1.normal) < 2e-3


def test_mesh_helper():
    pts, tri = rectangle_mesh(2.0, 1.0, 4, 2)
    assert pts.shape == (15, 2) and tri.shape == (16, 3)
    e1 = pts[tri[:, 1]] - pts[tri[:, 0]]
    e2 = pts[tri[:, 2]] - pts[tri[:, 0]]
    area = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    assert np.all(area > 0) and area.sum() == pytest.approx(2.0)
    assert len(boundary_nodes(tri)) == 12


def test_crossed_mesh_helper():
    pts, tri = rectangle_mesh(2.0, 1.0, 4, 2, "crossed")
    assert pts.shape == (15 + 8, 2) and tri.shape == (32, 3)
    e1 = pts[tri[:, 1]] - pts[tri[:, 0]]
    e2 = pts[tri[:, 2]] - pts[tri[:, 0]]
    area = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    assert np.allclose(area, 2.0 / 32) and area.sum() == pytest.approx(2.0)
    assert len(boundary_nodes(tri)) == 12
    assert np.allclose(pts[15 + 1 + 4 * 1], [0.75, 0.75])     # centre of cell (1, 1)
    with pytest.raises(ValueError, match="pattern"):
        rectangle_mesh(2.0, 1.0, 4, 2, "left")


def test_crossed_fields_symmetric_for_odd_cell_counts():
    """The crossed mesh is mirror-symmetric for any nx, ny (the union jack only for even ones)."""
    n = 21
    pts, tri, p, f = squeeze(n, "crossed")
    mirror = {(round(x, 9), round(y, 9)): k for k, (x, y) in enumerate(pts)}
    for flip in (lambda x, y: (L - x, y), lambda x, y: (x, W - y)):
        idx = [mirror[tuple(round(c, 9) for c in flip(x, y))] for x, y in pts]
        assert np.allclose(p, p[idx], rtol=1e-12, atol=1e-15)
    pts, tri, p, f = slider(n, pattern="crossed")
    idx = [mirror[(round(x, 9), round(W - y, 9))] for x, y in pts]
    assert np.allclose(p, p[idx], rtol=1e-12, atol=1e-15)
    assert f.shear_lower[1] == pytest.approx(0.0, abs=1e-9 * abs(f.shear_lower[0]))


def test_dirichlet_values():
    pts, tri = rectangle_mesh(1.0, 1.0, 6, 6)
    b = boundary_nodes(tri)
    p = solve_reynolds_2d(pts, tri, 1.0, (0.0, 0.0), (0.0, 0.0), ETA, dirichlet=(b, 1.0 + pts[b, 0]))
    assert np.allclose(p, 1.0 + pts[:, 0])    # harmonic, linear data: exact

"""Verification cases of formsim.lubrication for ``formsim verify`` (Hol 2013 section 3.5).

Hamrock's fixed-incline slider and the parallel squeeze film (Table 3.1, eq. 3.26-3.33) at the
mesh densities the thesis quotes (< 1 % error from 20 resp. 10 elements), the observed order of
convergence, the 2D squeeze film (union-jack mesh) and slider (crossed mesh) with side
leakage against 100 x 100 references, and the smooth-surface limit of the flow factors. About
0.5 s in total.
"""
from __future__ import annotations

import numpy as np

from formsim.lubrication.flow_factors import flow_factors
from formsim.lubrication.reynolds import (forces_1d, forces_2d, rectangle_mesh, solve_reynolds_1d,
                                          solve_reynolds_2d)
from formsim.verification import Case

_L, _H0, _DH, _V, _W, _ETA = 10.0, 2.0, 2.0, 10.0, 10.0, 0.06e-6   # Table 3.1 (mm, s, MPa)
_SRC = "Hol (2013) Table 3.1, eq. 3.26-3.33"


def _slider(n: int):
    x = np.linspace(0.0, _L, n + 1)
    h = _H0 + _DH * (1.0 - x / _L)
    p = solve_reynolds_1d(x, h, _V, 0.0, _ETA)
    f = forces_1d(x, h, _V, 0.0, _ETA, p)
    scale = _ETA * _V * _L / _DH
    return f.normal / (scale * _L / _DH), f.shear_lower / scale, f.shear_upper / scale


def _squeeze_2d(n: int) -> tuple[float, float]:
    pts, tri = rectangle_mesh(_L, 5.0, n, n)
    p = solve_reynolds_2d(pts, tri, _DH, (0.0, 0.0), (0.0, 0.0), _ETA, dhdt=-_W)
    f = forces_2d(pts, tri, _DH, (0.0, 0.0), (0.0, 0.0), _ETA, p)
    return f.normal, f.shear_norm_lower


def _slider_2d(n: int, pattern: str) -> tuple[float, float]:
    """F_Z, F_XY1 of the fixed-incline slider with side leakage (p = 0 on the whole boundary)."""
    pts, tri = rectangle_mesh(_L, 5.0, n, n, pattern)
    h = _H0 + _DH * (1.0 - pts[:, 0] / _L)
    p = solve_reynolds_2d(pts, tri, h, (_V, 0.0), (0.0, 0.0), _ETA)
    f = forces_2d(pts, tri, h, (_V, 0.0), (0.0, 0.0), _ETA, p)
    return f.normal, f.shear_norm_lower


def cases() -> list[Case]:
    H0 = _H0 / _DH
    load = 6 * np.log((H0 + 1) / H0) - 12 / (1 + 2 * H0)
    fx1 = 4 * np.log(H0 / (H0 + 1)) + 6 / (1 + 2 * H0)
    fx2 = 2 * np.log(H0 / (H0 + 1)) + 6 / (1 + 2 * H0)
    w20, f1, f2 = _slider(20)
    ns = np.array([5, 10, 20, 40, 80])
    errs = [abs(_slider(n)[0] - load) / load for n in ns]
    order = -np.polyfit(np.log(ns), np.log(errs), 1)[0]
    x = np.linspace(0.0, _L, 21)
    p = solve_reynolds_1d(x, _DH, 0.0, 0.0, _ETA, dhdt=-_W)
    squeeze = forces_1d(x, _DH, 0.0, 0.0, _ETA, p).normal / (_ETA * _W * _L ** 3 / _DH ** 3)
    phi_p, phi_s = flow_factors([1e4], 1.0)
    fz20, fs20 = _squeeze_2d(20)
    fz100, fs100 = _squeeze_2d(100)
    sz20, ss20 = _slider_2d(20, "crossed")
    sz100, ss100 = _slider_2d(100, "crossed")
    return [
        Case("lubrication: slider load W, 20 elements", float(load), float(w20), 0.01, source=_SRC),
        Case("lubrication: slider shear F_X1, 20 elements", float(fx1), float(f1), 0.01, source=_SRC),
        Case("lubrication: slider shear F_X2, 20 elements", float(fx2), float(f2), 0.01, source=_SRC),
        Case("lubrication: slider load, observed order (5-80 el.)", 2.0, float(order), 0.2,
             relative=False, source="Hol (2013) Fig. 3.5"),
        Case("lubrication: squeeze film load, 20 elements", 1.0, float(squeeze), 0.01, source=_SRC),
        Case("lubrication: 2D squeeze (side leakage) F_Z, 20x20 vs 100x100", fz100, fz20, 0.01,
             source="Hol (2013) Fig. 3.10"),
        Case("lubrication: 2D squeeze (side leakage) F_XY1, 20x20 vs 100x100", fs100, fs20, 0.01,
             source="Hol (2013) Fig. 3.10"),
        Case("lubrication: 2D slider (side leakage) F_Z, 20x20 vs 100x100 crossed", sz100, sz20, 0.01,
             source="Hol (2013) Fig. 3.10"),
        Case("lubrication: 2D slider (side leakage) F_XY1, 20x20 vs 100x100 crossed", ss100, ss20,
             0.01, source="Hol (2013) Fig. 3.10"),
        Case("lubrication: phi_p at h/Sq = 1e4", 1.0, float(phi_p[0]), 1e-6, relative=False,
             source="Hol (2013) eq. 3.5 limit"),
        Case("lubrication: phi_s at h/Sq = 1e4", 0.0, float(phi_s[0]), 1e-9, relative=False,
             source="Hol (2013) eq. 3.5 limit"),
    ]

"""Springback measures of a U-channel (NUMISHEET'93 benchmark B3) from a mid-surface polyline.

The B3 specimen is measured by three quantities (Makinouchi et al. (eds.), NUMISHEET'93,
benchmark B3; Da Silva Botelho et al., J. Achievements Mater. Manuf. Eng. 18 (2006) 275, as
quoted in github.com/kevin-tofu/scikit-fem-native, define theta1 as the angle between Ox, the
bottom, and the sidewall segment AB, theta2 as the angle between AB and the flange segment EF):

- theta1 [deg]: angle between the bottom and the sidewall, 90 without springback;
- theta2 [deg]: angle between the sidewall and the flange, 90 without springback;
- rho [mm]: radius of the sidewall (inf when it is straight).

Both angles are the angles of the material at its two corners (the interior angle of the
channel at the punch corner, and at the die corner between the wall and the flange), so an
opened wall gives theta1 > 90 whichever way the channel is drawn.

How formsim finds the bottom, the wall and the flange on a polyline (a choice: the official
figure with the positions of A, B, E, F could not be retrieved, see docs/physics.md "Springback
(after the stroke)"): the polyline runs from the symmetry line outward; the two bends are the two runs of nodes whose
discrete curvature exceeds ``bend_curvature_1_mm`` with the largest total turning angle (the
material on the punch and die radii, curvature about 1/5.4 1/mm in B3, against below 0.02 1/mm
of a curled sidewall). Bottom: the nodes before the first bend; sidewall: between the bends;
flange: after the second; each region loses ``margin_mm`` of arc length at its ends next to a
bend (the bending/unbending transition). Each region's direction is its chord, from its first
to its last node along the strip: O to the end of the bottom (O on the symmetry line), A to B
on the sidewall, E to F on the flange (F the strip's end). rho is the geometric least-squares
circle through the sidewall nodes, inf when they deviate from their total-least-squares line by
less than ``straight_tol_mm``. For straight bottoms and flanges the angles do not depend on
where the points lie; for a curved wall the chord AB turns by about (shift of A or B) / rho,
i.e. by less than one node spacing / rho [rad] between the choices of A and B.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

__all__ = ["B3Measures", "B3Regions", "b3_regions", "b3_measures", "springback_measures",
           "fit_line", "fit_circle", "discrete_curvature"]


@dataclass(frozen=True)
class B3Regions:
    """Node indices (int arrays, ascending) of the bottom, sidewall and flange regions."""

    bottom: np.ndarray
    sidewall: np.ndarray
    flange: np.ndarray


@dataclass(frozen=True)
class B3Measures:
    """theta1_deg, theta2_deg [deg], sidewall_radius_mm [mm] (inf when straight)."""

    theta1_deg: float
    theta2_deg: float
    sidewall_radius_mm: float

    def as_dict(self) -> dict:
        return {"theta1_deg": self.theta1_deg, "theta2_deg": self.theta2_deg,
                "sidewall_radius_mm": self.sidewall_radius_mm}


def discrete_curvature(points_mm) -> np.ndarray:
    """Unsigned curvature [1/mm] at each node of a polyline (n, 2): turning angle of the two
    adjacent segments over their mean length (0 at the two end nodes)."""
    p = np.asarray(points_mm, dtype=np.float64)
    d = np.diff(p, axis=0)
    L = np.hypot(d[:, 0], d[:, 1])
    ang = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    k = np.zeros(p.shape[0])
    k[1:-1] = np.abs(np.diff(ang)) / (0.5 * (L[:-1] + L[1:]))
    return k


def fit_line(points_mm) -> tuple[np.ndarray, np.ndarray, float]:
    """Total-least-squares line through points (m, 2): (centroid [mm], unit direction oriented
    from the first point towards the last, largest distance of a point from the line [mm])."""
    p = np.asarray(points_mm, dtype=np.float64)
    if p.shape[0] < 2:
        raise ValueError("a line needs at least two points")
    c = p.mean(axis=0)
    _, _, vt = np.linalg.svd(p - c, full_matrices=False)
    d = vt[0]
    if np.dot(p[-1] - p[0], d) < 0.0:
        d = -d
    normal = np.array([-d[1], d[0]])
    return c, d, float(np.max(np.abs((p - c) @ normal)))


def fit_circle(points_mm) -> tuple[np.ndarray, float, float]:
    """Geometric least-squares circle through points (m >= 3, 2): (centre [mm], radius [mm],
    rms distance of the points from the circle [mm]); started from the algebraic (Kasa) fit."""
    p = np.asarray(points_mm, dtype=np.float64)
    if p.shape[0] < 3:
        raise ValueError("a circle needs at least three points")
    c0 = p.mean(axis=0)
    q = p - c0
    A = np.column_stack([2.0 * q, np.ones(len(q))])
    sol, *_ = np.linalg.lstsq(A, np.sum(q * q, axis=1), rcond=None)
    centre = sol[:2]
    R = math.sqrt(max(sol[2] + centre @ centre, 0.0))

    def resid(v):
        return np.hypot(q[:, 0] - v[0], q[:, 1] - v[1]) - v[2]

    fit = least_squares(resid, np.array([centre[0], centre[1], R]), xtol=1e-15, ftol=1e-15,
                        gtol=1e-15, x_scale="jac")
    centre = fit.x[:2] + c0
    return centre, abs(float(fit.x[2])), float(np.sqrt(np.mean(fit.fun ** 2)))


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) indices of the runs of True in a boolean array."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(idx) > 1)
    starts = np.concatenate([[idx[0]], idx[breaks + 1]])
    ends = np.concatenate([idx[breaks], [idx[-1]]])
    return list(zip(starts.tolist(), ends.tolist()))


def b3_regions(points_mm, *, bend_curvature_1_mm: float = 0.05,
               margin_mm: float = 2.0) -> B3Regions:
    """Bottom, sidewall and flange nodes of a half-channel polyline (n, 2) [mm] that starts on
    the symmetry line (see the module docstring). Raises ValueError when the polyline does not
    have two bends or a region keeps fewer than three nodes."""
    p = np.asarray(points_mm, dtype=np.float64)
    k = discrete_curvature(p)
    d = np.diff(p, axis=0)
    ang = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    runs = _runs(k > bend_curvature_1_mm)

    def turning(run):
        a, b = run
        return abs(ang[min(b, len(ang) - 1)] - ang[max(a - 1, 0)])

    if len(runs) < 2:
        raise ValueError(f"the polyline has {len(runs)} bend(s) above "
                         f"{bend_curvature_1_mm} 1/mm; a U-channel half has two")
    bends = sorted(sorted(runs, key=turning)[-2:])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(d[:, 0], d[:, 1]))])
    nodes = np.arange(p.shape[0])
    (a1, b1), (a2, b2) = bends
    bottom = nodes[(nodes < a1) & (s <= s[a1] - margin_mm)]
    wall = nodes[(nodes > b1) & (nodes < a2) & (s >= s[b1] + margin_mm) & (s <= s[a2] - margin_mm)]
    flange = nodes[(nodes > b2) & (s >= s[b2] + margin_mm)]
    for name, r in (("bottom", bottom), ("sidewall", wall), ("flange", flange)):
        if r.size < 3:
            raise ValueError(f"the {name} keeps {r.size} nodes (needs 3) after the "
                             f"{margin_mm} mm margins")
    return B3Regions(bottom=bottom, sidewall=wall, flange=flange)


def _chord(points: np.ndarray) -> np.ndarray:
    """Unit vector from the first to the last point."""
    d = points[-1] - points[0]
    return d / math.hypot(d[0], d[1])


def _angle_deg(u: np.ndarray, v: np.ndarray) -> float:
    return math.degrees(math.acos(float(np.clip(np.dot(u, v), -1.0, 1.0))))


def b3_measures(points_mm, regions: B3Regions | None = None, *,
                straight_tol_mm: float = 1e-6, **region_options) -> B3Measures:
    """theta1, theta2 [deg] and the sidewall radius [mm] of a half-channel polyline (n, 2)
    [mm] running from the symmetry line outward. ``regions`` (e.g. found on the shape at the
    end of the stroke and applied, node by node, to the sprung-back shape) default to
    :func:`b3_regions` of the polyline itself with ``region_options``."""
    p = np.asarray(points_mm, dtype=np.float64)
    reg = regions if regions is not None else b3_regions(p, **region_options)
    d_bottom, d_wall, d_flange = (_chord(p[r]) for r in (reg.bottom, reg.sidewall, reg.flange))
    dev = fit_line(p[reg.sidewall])[2]
    theta1 = _angle_deg(-d_bottom, d_wall)
    theta2 = _angle_deg(-d_wall, d_flange)
    radius = math.inf if dev < straight_tol_mm else fit_circle(p[reg.sidewall])[1]
    return B3Measures(theta1_deg=theta1, theta2_deg=theta2, sidewall_radius_mm=radius)


def springback_measures(formed_mm, sprung_mm, **options) -> tuple[B3Measures, B3Measures]:
    """(before, after): the measures of the end-of-stroke shape and of the sprung-back shape
    (both (n, 2) [mm], node by node), on the regions found on the end-of-stroke shape (the
    material of the bottom, wall and flange under the tools). ``options``: ``straight_tol_mm``
    and the keywords of :func:`b3_regions`."""
    straight = {k: options.pop(k) for k in ("straight_tol_mm",) if k in options}
    regions = b3_regions(formed_mm, **options)
    return (b3_measures(formed_mm, regions, **straight),
            b3_measures(sprung_mm, regions, **straight))

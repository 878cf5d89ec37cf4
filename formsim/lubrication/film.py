"""Film thickness of the deformed roughness, starvation, and the scheme 3.1 decomposition.

Hol (2013) section 3.3.2-3.3.3. Heights z [mm] are relative to the mean plane of the undeformed
sheet roughness, positive towards the tool; phi(z) [1/mm] is their density. The boundary model
gives the crushing height d [mm] and the raise U [mm] of the non-contacting surface; the tool
plane sits at the contact level s = d - U of the original heights, so the bars below s are the
lubricant pockets:

    alpha_lub = int_-inf^s phi dz                         (eq. 3.12, fractional film area)
    V_lub / A_nom = int_-inf^s (s - z) phi dz             (eq. 3.7, pocket volume per area)
    h = V_lub / A_lub = V_lub / (A_nom alpha_lub)         (eq. 3.9, mean film thickness)

:class:`FilmTable` holds the cumulative distribution F(z) on a uniform grid; inside a cell F is
linear and the pocket volume V(s) = int F dz is integrated exactly from it, so
:func:`film_kernel` (jitted, O(1)) and the vectorised :func:`film_thickness` agree to rounding.
This is the one film function of formsim: the boundary model reports the contact level s, the
friction tables store s on their (p, eps) grid, and the forming kernels, the friction tables'
pocket fields and the Stribeck test case all take h and alpha_lub from the sheet's FilmTable at
s (``formsim.friction.boundary.Tribosystem.film``).

Starvation (section 3.3.2): the applied film is h_applied = lubricant mass per area / density
(the lubricant card); the point is starved when the film the pockets need, h of eq. 3.9, exceeds
h_applied (the thesis' criterion, applied as printed). Then p_lub = 0 and friction is boundary
friction only.

Scheme 3.1 (:func:`decompose_kernel`): p_sol = p_nom - p_lub (load on the asperities),
tau_tot = tau_sol + alpha_lub tau_lub (eq. 3.11), mu = tau_tot / p_nom (eq. 3.13). Pressures and
stresses in MPa.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import numpy as np

from formsim.jit import njit


@dataclass(frozen=True, eq=False)
class FilmTable:
    """F(z) [-] on the uniform grid z0 + i dz [mm] (i = 0 .. n-1) and the void volume V [mm].

    cdf[0] = 0 at the lowest height and cdf[-1] = 1 at the highest; void[i] = int_-inf^z_i F dz
    = int_-inf^z_i (z_i - z) phi dz, integrated exactly from the piecewise-linear F. The arrays
    are plain float64; :attr:`packed` holds both in one row for :func:`film_kernel`.
    """

    z0: float
    dz: float
    cdf: np.ndarray
    void: np.ndarray

    @cached_property
    def packed(self) -> np.ndarray:
        """(1, 2 n) float64: cdf then void in one row, the layout :func:`film_kernel` reads."""
        return np.ascontiguousarray(np.concatenate([self.cdf, self.void])[None, :])

    @property
    def z_max(self) -> float:
        """Highest tabulated height [mm] (top of the roughness)."""
        return self.z0 + self.dz * (self.cdf.size - 1)

    @classmethod
    def from_cdf(cls, cdf: Callable, z_min: float, z_max: float, n: int = 4001) -> "FilmTable":
        """Tabulate a cumulative distribution ``cdf(z)`` [-] on n points of [z_min, z_max] [mm]."""
        if not (z_max > z_min) or n < 3:
            raise ValueError("FilmTable needs z_max > z_min and at least 3 grid points")
        z = np.linspace(z_min, z_max, n)
        F = np.clip(np.asarray(cdf(z), dtype=np.float64), 0.0, 1.0)
        F = np.maximum.accumulate(F - F[0])
        if not F[-1] > 0.0:
            raise ValueError("the distribution has no mass on [z_min, z_max]")
        F /= F[-1]
        dz = (z_max - z_min) / (n - 1)
        void = np.concatenate([[0.0], np.cumsum(0.5 * dz * (F[1:] + F[:-1]))])
        return cls(z0=float(z_min), dz=float(dz), cdf=np.ascontiguousarray(F),
                   void=np.ascontiguousarray(void))

    @classmethod
    def from_pdf(cls, pdf: Callable, z_min: float, z_max: float, n: int = 4001,
                 refine: int = 8) -> "FilmTable":
        """From a density ``pdf(z)`` [1/mm], integrated by the trapezoidal rule on a grid
        ``refine`` times finer than the table, normalised to one on [z_min, z_max]."""
        fine = np.linspace(z_min, z_max, (n - 1) * refine + 1)
        phi = np.clip(np.asarray(pdf(fine), dtype=np.float64), 0.0, None)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (phi[1:] + phi[:-1]) * np.diff(fine))])
        return cls.from_cdf(lambda z: np.interp(z, fine, cum), z_min, z_max, n)

    @classmethod
    def from_distribution(cls, dist, n: int = 4001) -> "FilmTable":
        """From a :class:`formsim.surface.HeightDistribution` (its exact spline cdf)."""
        return cls.from_cdf(dist.cdf, dist.z_min, dist.z_max, n)

    @classmethod
    def from_grid(cls, z: np.ndarray, phi: np.ndarray, n: int | None = None) -> "FilmTable":
        """From phi [1/mm] tabulated at increasing heights z [mm] (e.g. the boundary model's
        ``HeightGrid``), piecewise linear between the points."""
        z = np.asarray(z, dtype=np.float64)
        phi = np.asarray(phi, dtype=np.float64)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (phi[1:] + phi[:-1]) * np.diff(z))])
        return cls.from_cdf(lambda q: np.interp(q, z, cum), float(z[0]), float(z[-1]),
                            n or min(z.size, 4001))


@njit(inline="always")
def film_kernel(s, z0, dz, tab, k, a, n):
    """(h [mm], alpha_lub [-]) at the contact level s = d - U [mm] (Hol 2013 eq. 3.9, 3.12).

    z0 [mm], dz [mm]: the grid of a :class:`FilmTable`; its cdf F [-] and void volume V [mm]
    are read in place from row k of the 2D array ``tab``: F at tab[k, a : a + n], V at
    tab[k, a + n : a + 2 n] (:attr:`FilmTable.packed` with k = a = 0, or a friction-table row of
    :mod:`formsim.friction.table_law`). Reading in place, not through views, keeps the forming
    laws free of array reference counting per point. Below the lowest height there are no
    pockets: (0, 0). Above the highest the film is the full gap (alpha_lub 1).
    """
    t = (s - z0) / dz
    if t <= 0.0:
        return 0.0, 0.0
    if t >= n - 1:
        return tab[k, a + n + n - 1] + (s - z0 - dz * (n - 1)), 1.0
    i = int(t)
    if i > n - 2:
        i = n - 2
    tau = s - (z0 + dz * i)
    c0 = tab[k, a + i]
    slope = (tab[k, a + i + 1] - c0) / dz
    F = c0 + slope * tau
    V = tab[k, a + n + i] + c0 * tau + 0.5 * slope * tau * tau
    if F <= 0.0:
        return 0.0, 0.0
    return V / F, F


@njit
def _film_thickness(s, z0, dz, tab, n, h, alpha_lub):
    for i in range(s.shape[0]):
        h[i], alpha_lub[i] = film_kernel(s[i], z0, dz, tab, 0, 0, n)


def film_thickness(table: FilmTable, d_mm, U_mm) -> tuple[np.ndarray, np.ndarray]:
    """Mean film thickness h [mm] (eq. 3.9) and film area fraction alpha_lub [-] (eq. 3.12).

    d_mm: crushing height d [mm], U_mm: raise U of the non-contacting surface [mm] (boundary
    model, Hol 2013 section 2.3), scalars or arrays of one shape.
    """
    s = np.asarray(d_mm, dtype=np.float64) - np.asarray(U_mm, dtype=np.float64)
    flat = np.ascontiguousarray(s.ravel())
    if not np.all(np.isfinite(flat)):
        raise ValueError("film_thickness: d and U must be finite")
    h = np.empty_like(flat)
    a = np.empty_like(flat)
    _film_thickness(flat, table.z0, table.dz, table.packed, table.cdf.size, h, a)
    return h.reshape(s.shape), a.reshape(s.shape)


def applied_film_mm(lubricant, amount_g_m2: float) -> float:
    """Mean applied film h_applied [mm] from the lubricant amount [g/m^2] and the density of the
    lubricant card (``Lubricant.film_thickness_mm``; density 0.9 g/cm^3 is an assumption)."""
    if not (amount_g_m2 >= 0.0 and math.isfinite(amount_g_m2)):
        raise ValueError(f"lubricant amount must be non-negative [g/m^2], got {amount_g_m2}")
    return float(lubricant.film_thickness_mm(amount_g_m2))


def is_starved(h_required_mm, h_applied_mm) -> np.ndarray:
    """Per point: starvation of lubricant (Hol 2013 section 3.3.2), h > h_applied [mm]."""
    return np.asarray(h_required_mm, dtype=np.float64) > np.asarray(h_applied_mm, dtype=np.float64)


@njit(inline="always")
def decompose_kernel(p_nom, p_lub, mu_b, tau_lub, alpha_lub):
    """Scheme 3.1 at one point: (p_sol [MPa], tau_sol [MPa], tau_tot [MPa], mu [-]).

    p_sol = p_nom - p_lub carried by the asperities, tau_sol = mu_b p_sol with the boundary
    friction mu_b [-] at p_sol; tau_tot = tau_sol + alpha_lub tau_lub (eq. 3.11); mu = tau_tot /
    p_nom (eq. 3.13), evaluated as mu_b (p_sol / p_nom) + alpha_lub tau_lub / p_nom so that mu is
    exactly mu_b where p_lub = tau_lub = 0 (boundary or starved points); mu = mu_b where p_nom
    <= 0 (friction at vanishing load). p_nom, p_lub, tau_lub in MPa, alpha_lub [-].
    """
    p_sol = p_nom - p_lub
    tau_sol = mu_b * p_sol
    tau_tot = tau_sol + alpha_lub * tau_lub
    mu = (mu_b * (p_sol / p_nom) + alpha_lub * tau_lub / p_nom) if p_nom > 0.0 else mu_b
    return p_sol, tau_sol, tau_tot, mu


@njit
def _decompose(p_nom, p_lub, mu_b, tau_lub, alpha_lub, p_sol, tau_sol, tau_tot, mu):
    for i in range(p_nom.shape[0]):
        p_sol[i], tau_sol[i], tau_tot[i], mu[i] = decompose_kernel(p_nom[i], p_lub[i], mu_b[i],
                                                                   tau_lub[i], alpha_lub[i])


def decompose(p_nom, p_lub, mu_b, tau_lub, alpha_lub) -> tuple[np.ndarray, ...]:
    """:func:`decompose_kernel` on arrays (broadcast to one shape): (p_sol [MPa], tau_sol [MPa],
    tau_tot [MPa], mu [-])."""
    args = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64)
                                 for a in (p_nom, p_lub, mu_b, tau_lub, alpha_lub)))
    flat = [np.ascontiguousarray(a.ravel()) for a in args]
    outs = [np.empty_like(flat[0]) for _ in range(4)]
    _decompose(*flat, *outs)
    return tuple(o.reshape(args[0].shape) for o in outs)

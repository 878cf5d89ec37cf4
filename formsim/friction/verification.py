"""Verification cases of the boundary-lubrication friction model (``formsim verify``).

Rung 5 of the verification ladder (docs/physics.md, section "Verification ladder"): the
ideal-plastic limit of the normal-loading model, Challen & Oxley limits, the ellipse of a
rasterised patch, the fixed point of the junction-growth iteration, and the thesis' published
numbers and trends on the shipped tribosystem card (Hol 2013, sections 2.5, 4.4.4 and 5.2.2).
"""
from __future__ import annotations

import math

import numpy as np

from formsim import models_dir
from formsim.verification import Case

#: the shipped tribosystem card the thesis comparisons use, inside :func:`formsim.models_dir`
CARD = ("tribosystems", "dc06_n6130.toml")

#: mean flange pressure [MPa] of the thesis' top-hat at 25 kN (Table 5.1): the whole-strip
#: blankholder force over the two flanges, 25e3 N / (2 x 48 mm x 25 mm)
FLANGE_PRESSURE_MPA = 25e3 / (2 * 48.0 * 25.0)

#: friction on the flat die region, Hol (2013) section 5.2.2 (A1, "mu ~ 0.17", 0.6 g/m^2, 25 kN)
THESIS_FLANGE_MU = 0.17

#: tolerance on THESIS_FLANGE_MU: the rounding of the published two-digit value (0.005) and three
#: times the scatter sigma_u = 0.003 the thesis found between the friction curves of different
#: surface scans (section 4.6.2). The shipped card's synthetic EDT surface is calibrated to the
#: thesis' friction (issue 22, docs/calibration.md: A1 is one of its targets), so the shape of
#: its height distribution, which the thesis does not publish, no longer needs a term of its own
#: (the card before the calibration, Ssk -1.5, Sku 5.5, gave 0.146 and needed 0.015 more)
FLANGE_MU_TOL = 0.005 + 3 * 0.003

#: sliding over loading real contact area measured by the thesis: "a factor of 3 over the complete
#: range of nominal contact pressures" (section 4.4.4); one significant figure: +-0.5
THESIS_SLIDING_RATIO, SLIDING_RATIO_TOL = 3.0, 0.5


def _ellipse_case() -> Case:
    from formsim.friction.ploughing import label_patches, patch_ellipses

    n, A, B, phi = 161, 40.0, 15.0, math.radians(30.0)
    y, x = np.mgrid[0:n, 0:n] - n // 2
    xr = x * math.cos(phi) + y * math.sin(phi)
    yr = -x * math.sin(phi) + y * math.cos(phi)
    labels, k = label_patches((xr / A) ** 2 + (yr / B) ** 2 <= 1.0)
    e = patch_ellipses(labels, k)
    return Case("friction: rasterised ellipse semi-major axis [px]", A, float(e.a[0]), 0.02,
                source="second central moments, section 2.4.2")


def _junction_cases(tribo) -> list[Case]:
    """alpha_S / alpha_L against the fixed point of scheme 2.2, and against the thesis' factor 3."""
    from formsim.friction import evaluate
    from formsim.friction.boundary import _ploughing

    m = tribo.model
    direction = math.radians(tribo.card.surfaces.sliding_direction_deg)
    out = []
    for p in (1.0, 20.0, 60.0):
        r = evaluate(tribo, p, 0.0)
        ratio = r.alpha_slide / r.alpha_load
        # scheme 2.2 stops at alpha_S = nu(mu) alpha_S1 with alpha_S1 = 2 alpha_L (eq. 2.26-2.27);
        # converged: the next iterate moves by less than the iteration tolerance; a cycle around
        # a jump of mu(alpha): its mean, within the cycle's width (about 1 % of alpha)

        def closed(mu):
            return m.sliding_factor * math.sqrt(1.0 + m.junction_growth_k * mu ** 2)

        if r.junction_converged:
            # the last iterate took mu from the one before, at most junction_tol away: the ratio
            # differs from closed(mu) by at most the tolerance plus the change of closed(mu) over
            # that distance
            a, tol = r.alpha_slide, m.junction_tol
            drift = max(abs(closed(_ploughing(tribo, p, a + d, direction).mu) - closed(r.mu))
                        for d in (-tol, tol))
            out.append(Case(f"friction: alpha_S/alpha_L = 2 sqrt(1 + k mu^2) ({p:g} MPa, converged)",
                            closed(r.mu), ratio, tol / r.alpha_load + drift, relative=False,
                            source="Hol (2013) eq. 2.26-2.27"))
        else:
            out.append(Case(f"friction: alpha_S/alpha_L = 2 sqrt(1 + k mu^2) ({p:g} MPa, cycle mean)",
                            closed(r.mu), ratio, 0.01, source="Hol (2013) eq. 2.26-2.27"))
        if p != 20.0:
            out.append(Case(f"friction: sliding/loading real contact area ({p:g} MPa)",
                            THESIS_SLIDING_RATIO, ratio, SLIDING_RATIO_TOL, relative=False,
                            source="Hol (2013) 4.4.4: a factor of 3"))
    return out


def cases() -> list[Case]:
    from formsim.friction import evaluate, load_tribosystem
    from formsim.friction.ploughing import challen_oxley, critical_angles, mu_wear

    card = models_dir().joinpath(*CARD)
    out = []
    f = 0.46
    c = math.acos(f)
    out.append(Case("friction: Challen & Oxley wave theta -> 0", f / (1 + math.pi / 2 + c + math.sqrt(1 - f * f)),
                    float(challen_oxley(1e-9, f)), 1e-6,
                    source="docs/physics.md, Errata: eq. 2.38 (limit)"))
    t1, _ = critical_angles(0.8)
    out.append(Case("friction: wave = wear = 1 at theta_c1 (f_C 0.8)", 1.0,
                    0.5 * (float(challen_oxley(t1 * (1 - 1e-12), 0.8)) + float(mu_wear(t1, 0.8))), 1e-9,
                    source="docs/physics.md, Errata: eq. 2.40-2.41"))
    out.append(_ellipse_case())
    ideal = load_tribosystem(card, [
        "material.overrides=['hardening.law=\"constant\"', 'hardening.sigma_y=150.0']",
        "model.persistence_eta=0.0", "model.bar_shear_factor_S=0.0"])
    r = evaluate(ideal, 10.0, 0.0)
    out.append(Case("friction: ideal-plastic alpha_load = p/H (10 MPa)", 10.0 / ideal.H_MPa, r.alpha_load,
                    1e-6, relative=False, source="Hol (2013) eq. 2.22 with constant sigma_y, eta = S = 0"))
    tribo = load_tribosystem(card)
    out.extend(_junction_cases(tribo))
    mu = {(p, e): evaluate(tribo, p, e).mu for p, e in ((1.0, 0.0), (60.0, 0.0), (10.0, 0.0), (10.0, 0.3))}
    out.append(Case("friction: rise of mu from 1 to 60 MPa, strain 0 (must be 0)", 0.0,
                    max(0.0, mu[60.0, 0.0] - mu[1.0, 0.0]), 0.0, relative=False,
                    source="Hol (2013) 2.5, Fig. 2.8: mu falls with pressure"))
    out.append(Case("friction: rise of mu from strain 0 to 0.3, 10 MPa (must be 0)", 0.0,
                    max(0.0, mu[10.0, 0.3] - mu[10.0, 0.0]), 0.0, relative=False,
                    source="Hol (2013) 2.5, Fig. 2.8: mu falls with bulk strain"))
    flange = evaluate(tribo, FLANGE_PRESSURE_MPA, 0.0).mu
    out.append(Case(f"friction: mu at the top-hat flange pressure ({FLANGE_PRESSURE_MPA:.1f} MPa)",
                    THESIS_FLANGE_MU, flange, FLANGE_MU_TOL, relative=False,
                    source="Hol (2013) 5.2.2 A1; tol: rounding + 3 sigma_u of 4.6.2"))
    return out

"""The lubrication stage: lubricant pressure on a contact surface from its film and speeds.

Hol (2013) scheme 3.1 splits an increment of the mixed-lubrication model into a surface problem
(the averaged Reynolds equation over the lubricated contact zones, section 3.4.3) and a point
problem (the boundary model at the asperity load p_sol = p_nom - p_lub, chapter 2). This
module is the surface problem; the point problem is a friction law
(:mod:`formsim.friction.law`). A solver calls, every step and per contact surface (a sheet
face), first the stage and then the law; the stage reads the film the law stored at the end of
the previous step.

Every stage is compiled with the one signature :data:`STAGE_SIGNATURE` so the solver's chunk
driver is compiled (and cached) once for every stage::

    stage(coord, conn, p_nom, v_slide, tool_id, dt_phys, params, settings, film, sstate,
          gstate, work, iwork, lub, counters) -> None

- ``coord`` float64 (dim, n): coordinates of the surface's points [mm] (the strip: one row, the
  arc length along the face; a shell mesh's patch: two rows in its tangent plane);
- ``conn`` int64 (n_e, k): the surface's connectivity (the strip: the chain (m, m + 1) of its
  contact points in order; a shell patch: its triangles);
- ``p_nom`` [MPa] (n,), ``v_slide`` [mm/s] (n, 2) *physical* sliding velocity sheet minus tool in
  the tangent plane (the strip: component 0 along the face, 1 across it, 0), ``tool_id`` int64
  (n,) (-1 no contact), ``dt_phys`` [s];
- ``params`` float64 (n_tools, n_par): per-tool settings (:data:`SP_ETA` ...);
- ``settings`` float64 (N_SETTINGS,): settings of the whole surface (:data:`SET_EVERY`);
- ``film`` float64 (n, >= 2): the law's state, whose column 0 is the film h^{n-1} [mm] and
  column 1 h^{n-2} [mm] (the contract between a law with a stage and its stage);
- ``sstate`` float64 (n, N_SSTATE) per-point stage state, ``gstate`` float64 (N_GSTATE,) the
  surface's stage state (calls so far);
- ``work`` float64 (N_WORK, n), ``iwork`` int64 (n, N_IWORK): scratch (no allocation in the
  time loop);
- ``lub`` float64 (n, N_LUB) written: the result per point, columns :data:`L_P_LUB` ...;
- ``counters`` int64 (N_COUNTERS,) incremented (:data:`STAGE_COUNTERS` names them).

Dry laws run with :func:`no_stage` (writes nothing). :func:`reynolds_1d_stage` is the strip's:
the 1D averaged Reynolds equation along each chain; the 2D averaged Reynolds equation on a
shell patch (the thesis' interface elements, chapter 3; :func:`formsim.lubrication.reynolds.
solve_reynolds_2d` solves it on triangles) fits behind the same signature with ``coord`` of two
rows and triangles in ``conn``.

Scheme of :func:`reynolds_1d_stage` (Hol 2013 section 3.4.3, with the choices of
docs/physics.md "Choices: mixed lubrication"):

1. A point is lubricated (``L_ACTIVE`` = 1) when it is in contact and not starved: its film
   h^{n-1} does not exceed the applied film h_applied (section 3.3.2; a starved point has
   unfilled pockets, its lubricant is at the ambient pressure and it ends a zone). Zones are
   the runs of lubricated points in contact with the same tool (:func:`formsim.lubrication.
   reynolds.zone_walk`, the one zone walk); a point whose film is closed (h = 0) is a barrier
   inside its zone.
2. Every ``settings[SET_EVERY]`` calls: the Reynolds pressure G on every zone (frame of the
   tool: v1 = the sheet's sliding speed, v2 = 0; smooth Reynolds or flow factors with the
   composite Sq of the tool's row; the squeeze term from the film history when the tool's
   ``SP_SQUEEZE`` is set) and the wall shear tau_1 (eq. 3.4). Every lubricated point of the solve
   counts in ``C_LUB_NODES``; those in sub-zones without a pressure to solve for (one or two
   points between zone ends, one point between barriers) in ``C_LUB_UNRESOLVED``.
3. p_lub^n = p_lub^{n-1} + omega (clip(G, 0, p_nom) - p_lub^{n-1}) with omega = the tool's
   ``SP_RELAX`` (held between solves), clipped to p_nom; a point where G or the held value
   exceeds p_nom counts in ``C_PLUB_CAPPED``. tau_lub = |tau_1| of the solve, or the Couette part
   eta |v| / h between solves.
"""
from __future__ import annotations

import math

import numpy as np
from numba import types

from formsim.jit import njit
from formsim.lubrication.reynolds import (N_SUB, N_ZONE, SZ_FIRST, SZ_LAST, SZ_ZONE, Z_FIRST,
                                          Z_LAST, local_film_rate_1d_kernel,
                                          reynolds_1d_subzones_kernel,
                                          wall_shear_1d_subzones_kernel, zone_walk)

# columns of ``lub`` (the stage's result per point)
L_P_LUB = 0        # lubricant pressure p_lub [MPa]
L_TAU_LUB = 1      # lubricant shear stress tau_lub [MPa]
L_ACTIVE = 2       # 1 = lubricated (in contact, pockets filled), 0 = dry or starved
L_ZONE = 3         # first point of the point's zone, -1 none
L_P_REYNOLDS = 4   # Reynolds pressure of the latest solve, before clip and relaxation [MPa]
N_LUB = 5
#: named outputs of a stage beyond what the law reports (name, unit, column of ``lub``)
STAGE_OUTPUTS = (("lub_zone", "-", L_ZONE), ("p_reynolds", "MPa", L_P_REYNOLDS))

# per-tool settings ``params[k]``
SP_ETA = 0         # viscosity [MPa s]
SP_SQ = 1          # composite RMS roughness of the flow factors [mm] (0: smooth Reynolds)
SP_GAMMA = 2       # Peklenik lay [-]
SP_HAPPLIED = 3    # applied film [mm]
SP_RELAX = 4       # relaxation factor of p_lub per solve [-]
SP_SQUEEZE = 5     # 1 = squeeze term dh/dt from the film history, 0 = quasi-steady
N_SPARAMS = 6
# settings of the surface ``settings``
SET_EVERY = 0      # solve every this many calls [-]
N_SETTINGS = 1
# per-point stage state ``sstate``
SS_P_LUB = 0       # p_lub^{n-1} [MPa]
SS_P_REYNOLDS = 1  # Reynolds pressure of the latest solve [MPa]
N_SSTATE = 2
# surface state ``gstate``
G_CALLS = 0        # calls so far
N_GSTATE = 1
# rows of ``work``
W_X, W_H, W_V1, W_V2, W_DHDT, W_RATE, W_G, W_TAU1, W_TAU2, W_ETA, W_SQ, W_GAMMA = range(12)
W_THOMAS = 12      # 4 rows of the tridiagonal solver
N_WORK = 16
# columns of ``iwork``
I_KEY = 0
I_ZONES = 1        # N_ZONE columns
I_SUBS = I_ZONES + N_ZONE   # N_SUB columns
N_IWORK = I_SUBS + N_SUB
# entries of ``counters``
C_PLUB_CAPPED = 0      # Reynolds pressure (or held p_lub) above p_nom, capped
C_LUB_NODES = 1        # lubricated points (h > 0) per Reynolds solve, summed
C_LUB_UNRESOLVED = 2   # of those, in sub-zones without a pressure to solve (p_lub = 0)
STAGE_COUNTERS = ("p_lub_capped", "lubricated_nodes", "lubricated_nodes_unresolved")

_f1 = types.float64[::1]
_f2 = types.float64[:, ::1]
_i1 = types.int64[::1]
_i2 = types.int64[:, ::1]
#: the numba signature of every lubrication stage (``@njit(STAGE_SIGNATURE)``)
STAGE_SIGNATURE = types.void(_f2, _i2, _f1, _f2, _i1, types.float64, _f2, _f1, _f2, _f2, _f1,
                             _f2, _i2, _f2, _i1)
#: the numba type of a stage as a first-class function argument of the solver
STAGE_TYPE = types.FunctionType(STAGE_SIGNATURE)


@njit(STAGE_SIGNATURE)
def no_stage(coord, conn, p_nom, v_slide, tool_id, dt_phys, params, settings, film, sstate,
             gstate, work, iwork, lub, counters):
    """The stage of a dry law: no lubricant pressure (``lub`` keeps its zeros)."""
    return


@njit(STAGE_SIGNATURE)
def reynolds_1d_stage(coord, conn, p_nom, v_slide, tool_id, dt_phys, params, settings, film,
                      sstate, gstate, work, iwork, lub, counters):
    """The strip's lubrication stage: 1D averaged Reynolds along the chain of contact points of
    one face (see the module docstring). conn must be the ordered chain (m, m + 1) (checked by
    :func:`chain_connectivity`); coord[0] the arc length along the face [mm]."""
    n = p_nom.shape[0]
    calls = gstate[G_CALLS]
    gstate[G_CALLS] = calls + 1.0
    every = settings[SET_EVERY]
    solve = every <= 1.0 or calls % every == 0.0
    key = iwork[:, I_KEY]
    zones = iwork[:, I_ZONES:I_ZONES + N_ZONE]
    subs = iwork[:, I_SUBS:I_SUBS + N_SUB]
    h = work[W_H]
    n_active = 0
    for i in range(n):
        k = tool_id[i]
        key[i] = -1
        h[i] = 0.0   # read only inside zones: the film row of a point out of contact stays untouched
        if k >= 0:
            h[i] = film[i, 0]
            if h[i] <= params[k, SP_HAPPLIED]:
                key[i] = k
                n_active += 1
    n_zones, n_subs = zone_walk(key, h, zones, subs) if n_active > 0 else (0, 0)
    g = work[W_G]
    tau1 = work[W_TAU1]
    if solve and n_active > 0:
        x = work[W_X]
        v1 = work[W_V1]
        v2 = work[W_V2]
        dhdt = work[W_DHDT]
        rate = work[W_RATE]
        for i in range(n):
            x[i] = coord[0, i]
            v1[i] = v_slide[i, 0]
            v2[i] = 0.0
            dhdt[i] = 0.0
        n_tools = params.shape[0]
        eta = work[W_ETA, :n_tools]
        sq = work[W_SQ, :n_tools]
        gamma = work[W_GAMMA, :n_tools]
        for k in range(n_tools):
            eta[k] = params[k, SP_ETA]
            sq[k] = params[k, SP_SQ]
            gamma[k] = params[k, SP_GAMMA]
        for s in range(n_subs):
            a = subs[s, SZ_FIRST]
            b = subs[s, SZ_LAST]
            z = subs[s, SZ_ZONE]
            # pressures solved for: the sub-zone less its ends at p = 0 (the zone's ends), or
            # less one pinned node between two barriers
            ends = (0 if a > zones[z, Z_FIRST] else 1) + (0 if b < zones[z, Z_LAST] else 1)
            free = b - a + 1 - ends if ends > 0 else b - a
            counters[C_LUB_NODES] += b - a + 1
            if free <= 0:
                counters[C_LUB_UNRESOLVED] += b - a + 1
            if b > a and params[key[a], SP_SQUEEZE] != 0.0:
                for m in range(a, b + 1):
                    rate[m] = (film[m, 0] - film[m, 1]) / dt_phys
                local_film_rate_1d_kernel(x[a:b + 1], h[a:b + 1], v1[a:b + 1], rate[a:b + 1],
                                          dhdt[a:b + 1])
        reynolds_1d_subzones_kernel(x, h, v1, v2, eta, dhdt, sq, gamma, key, zones, n_zones,
                                    subs, n_subs, work[W_THOMAS:W_THOMAS + 4], g)
        wall_shear_1d_subzones_kernel(x, h, v1, v2, eta, g, key, subs, n_subs, tau1,
                                      work[W_TAU2])
    for i in range(n):
        k = tool_id[i]
        if k < 0 and lub[i, L_ACTIVE] == 0.0:
            continue   # out of contact and not lubricated before: its zeros (and zone -1) stand
        pn = p_nom[i]
        active = key[i] >= 0
        p_lub = sstate[i, SS_P_LUB]
        if not active:
            p_lub = 0.0
            sstate[i, SS_P_REYNOLDS] = 0.0
        elif solve:
            sstate[i, SS_P_REYNOLDS] = g[i]
            target = g[i]
            if target < 0.0:
                target = 0.0
            if target > pn:
                target = pn
            p_lub += params[k, SP_RELAX] * (target - p_lub)
            if g[i] > pn:
                counters[C_PLUB_CAPPED] += 1
        if p_lub > pn:
            p_lub = pn if pn > 0.0 else 0.0
            if not solve:
                counters[C_PLUB_CAPPED] += 1
        tau_lub = 0.0
        if active and h[i] > 0.0:
            if solve:
                tau_lub = abs(tau1[i])
            else:
                tau_lub = params[k, SP_ETA] * math.hypot(v_slide[i, 0], v_slide[i, 1]) / h[i]
        sstate[i, SS_P_LUB] = p_lub
        lub[i, L_P_LUB] = p_lub
        lub[i, L_TAU_LUB] = tau_lub
        lub[i, L_ACTIVE] = 1.0 if active else 0.0
        lub[i, L_P_REYNOLDS] = sstate[i, SS_P_REYNOLDS] if k >= 0 else 0.0
        lub[i, L_ZONE] = -1.0
    for z in range(n_zones):
        for i in range(zones[z, Z_FIRST], zones[z, Z_LAST] + 1):
            lub[i, L_ZONE] = zones[z, Z_FIRST]


def chain_connectivity(n: int) -> np.ndarray:
    """The ordered chain (m, m + 1), m = 0 .. n - 2, of n points along a face (int64 (n - 1, 2))."""
    m = np.arange(max(n - 1, 0), dtype=np.int64)
    return np.ascontiguousarray(np.column_stack([m, m + 1]))


def stage_params(eta_MPa_s: float, sq_mm: float, h_applied_mm: float, *, gamma: float = 1.0,
                 relaxation: float = 0.05, squeeze: bool = False) -> np.ndarray:
    """One per-tool row of :func:`reynolds_1d_stage` (float64 (N_SPARAMS,)): viscosity [MPa s],
    composite Sq [mm] (0: smooth Reynolds, Phi_p = I, Phi_s = 0), Peklenik gamma [-], applied
    film [mm], relaxation [-], squeeze flag."""
    row = np.zeros(N_SPARAMS)
    row[SP_ETA], row[SP_SQ], row[SP_GAMMA] = eta_MPa_s, sq_mm, gamma
    row[SP_HAPPLIED], row[SP_RELAX] = h_applied_mm, relaxation
    row[SP_SQUEEZE] = 1.0 if squeeze else 0.0
    return row


def stage_settings(every: int = 1) -> np.ndarray:
    """The surface settings of :func:`reynolds_1d_stage`: solve every ``every`` calls."""
    out = np.zeros(N_SETTINGS)
    out[SET_EVERY] = float(every)
    return out

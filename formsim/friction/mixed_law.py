"""The mixed-lubrication friction law: Hol (2013) scheme 3.1, the point part, with its stage.

Scheme 3.1 per contact point and increment (section 3.4.3) is split into a surface stage and a
point law. The stage (:func:`formsim.lubrication.stage.reynolds_1d_stage` on the strip) solves
the averaged Reynolds equation over the lubricated zones from the previous increment's film
h^{n-1} and sliding speeds and hands each point its lubricant pressure p_lub, lubricant shear
tau_lub and whether it is lubricated (in contact and not starved: h^{n-1} <= h_applied, section
3.3.2); its scheme, clipping, relaxation and counters are documented there. This law then does,
per point:

1. p_sol = p_nom - p_lub; the boundary model (the tool's friction table, bilinear in (p_sol,
   eps_eq), :func:`formsim.friction.table_law.table_lookup`) gives mu_b and the contact
   level s = d - U; the film h and its area fraction alpha_lub at s come from the one film
   function (:func:`formsim.friction.table_law.film_lookup`, i.e.
   :func:`formsim.lubrication.film.film_kernel` on the sheet's film table, eq. 3.9, 3.12);
   alpha = 1 - alpha_lub; tau_sol = mu_b p_sol.
2. tau_tot = tau_sol + alpha_lub tau_lub (eq. 3.11), :func:`formsim.lubrication.film.
   decompose_kernel`.
3. mu = tau_tot / p_nom (eq. 3.13); the film h^n (eq. 3.9) is stored for the next increment
   (state columns 0 and 1: h^n and h^{n-1}, read by the stage).
   Points out of contact keep the film of their unloaded surface, h at s(0, eps_eq): the film
   a point brings into a contact zone, from the table of the tool it last touched (tool 0
   before its first contact; the tools' tables differ only when the card gives tools their
   own tribosystems).

Assumptions added (documented, each a card setting): ``[friction] flattening`` (default
"reversible"): the film follows the table at the current (p_sol, eps_eq), as the thesis'
friction matrices (no history, section 2.5). "irreversible" (chapter 6 recommends history):
state column S_LEVEL keeps the lowest contact level s a point has reached, in and out of
contact, and h, alpha_lub (and alpha) come from that level, so asperities flattened by the die
shoulder stay flat after it. mu_b stays the table's at the current (p_sol, eps_eq): the tables
carry no ploughing friction of a plateau flattened by an earlier, higher load. The stage's
settings (``reynolds_every``, ``p_lub_relaxation``, ``squeeze``, ``flow_factors``) are
documented in :mod:`formsim.lubrication.stage` and docs/physics.md.

Regime (output column 1): 3 starved (in contact, not lubricated), 2 mixed (lubricated and
p_lub > 0, a closed point under its neighbours' pressure included), 1 boundary (other contact
points), 0 no contact. Units mm, s, MPa, viscosity MPa s.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from formsim.friction.law import (LAW_SIGNATURE, OUT_MU, OUT_REGIME, REGIME_BOUNDARY,
                                  REGIME_MIXED, REGIME_NONE, REGIME_STARVED, FrictionSetup, Output,
                                  Stage, reynolds_stage_outputs, tool_tribosystems)
from formsim.friction.table_law import (H_FLATTEN, OUT_ALPHA, OUT_H, OUT_TAU_SOL, TABLE_COUNTERS,
                                        count_lookup, film_lookup, load_tables, pack_table,
                                        stack_rows, table_info, table_lookup)
from formsim.jit import njit
from formsim.lubrication.film import decompose_kernel, film_thickness
from formsim.lubrication.flow_factors import composite_sq_mm
from formsim.lubrication.stage import (L_ACTIVE, L_P_LUB, L_TAU_LUB, STAGE_COUNTERS,
                                       reynolds_1d_stage, stage_params, stage_settings)

# per-point state columns (0 and 1 are the film the stage reads)
S_H = 0          # film h^{n-1} [mm]
S_H_PREV = 1     # film h^{n-2} [mm]
S_CELL = 2       # columns S_CELL, S_CELL + 1: the point's last table cell
S_LEVEL = 4      # lowest contact level s [mm] the point has reached (irreversible flattening)
S_EPS = 5        # strain at which the film of a point out of contact was last evaluated [-]
                 # (-1 while in contact: the skip test reads this column alone)
S_TOOL = 6       # the tool the point last touched (its table gives the film out of contact)
N_STATE = 7
#: output columns beyond those of the table law
OUT_P_LUB = 5
OUT_TAU_LUB = 6
OUTPUTS = (Output("mu", "-", OUT_MU, zone=True), Output("regime", "-", OUT_REGIME),
           Output("alpha", "-", OUT_ALPHA), Output("h", "um", OUT_H, scale=1e3),
           Output("tau_sol", "MPa", OUT_TAU_SOL), Output("p_lub", "MPa", OUT_P_LUB, zone=True),
           Output("tau_lub", "MPa", OUT_TAU_LUB))


@njit(LAW_SIGNATURE)
def mixed_law(p_nom, eps_eq, v_slide, temperature, tool_id, dt_phys, params, lub, state, out,
              counters):
    """The point part of scheme 3.1 of Hol (2013); see the module docstring.

    params[k]: the packed friction table and film table of tool k
    (:mod:`formsim.friction.table_law`) with its flattening flag; lub: the stage's p_lub [MPa],
    tau_lub [MPa] and lubricated flag per point.
    """
    n = p_nom.shape[0]
    n_out = out.shape[1]
    for i in range(n):
        k = tool_id[i]
        if k < 0 and eps_eq[i] == state[i, S_EPS]:
            continue   # out of contact now and before, strain unchanged: film and zeros stand
        contact = k >= 0
        pn = p_lub = tau_lub = 0.0
        if contact:
            state[i, S_TOOL] = k
            state[i, S_EPS] = -1.0   # in contact: the film out of contact is evaluated again after
            pn = p_nom[i]
            p_lub = lub[i, L_P_LUB]
            tau_lub = lub[i, L_TAU_LUB]
        else:
            state[i, S_EPS] = eps_eq[i]
            k = int(state[i, S_TOOL])   # out of contact: the unloaded film of the last tool
        # the boundary model at p_sol (0 out of contact) and the film at its contact level
        mu_b, level, ci, ce, flags = table_lookup(params, k, pn - p_lub, eps_eq[i],
                                                  int(state[i, S_CELL]), int(state[i, S_CELL + 1]))
        state[i, S_CELL] = ci
        state[i, S_CELL + 1] = ce
        if params[k, H_FLATTEN] != 0.0:
            level = min(level, state[i, S_LEVEL])
            state[i, S_LEVEL] = level
        h, alpha_lub = film_lookup(params, k, level)
        if not contact:
            for c in range(n_out):
                out[i, c] = 0.0
            state[i, S_H_PREV] = h
            state[i, S_H] = h
            continue
        active = lub[i, L_ACTIVE] != 0.0
        count_lookup(counters, pn - p_lub, flags)
        _, tau_sol, _, mu = decompose_kernel(pn, p_lub, mu_b, tau_lub, alpha_lub)
        # every column of a point in contact is written here (OUTPUTS: mu, regime, alpha, h,
        # tau_sol, p_lub, tau_lub)
        out[i, OUT_MU] = mu
        out[i, OUT_ALPHA] = 1.0 - alpha_lub
        out[i, OUT_P_LUB] = p_lub
        out[i, OUT_H] = h
        out[i, OUT_TAU_SOL] = tau_sol
        out[i, OUT_TAU_LUB] = tau_lub
        if not active:
            out[i, OUT_REGIME] = REGIME_STARVED
        elif p_lub > 0.0:
            out[i, OUT_REGIME] = REGIME_MIXED
        else:
            out[i, OUT_REGIME] = REGIME_BOUNDARY
        state[i, S_H_PREV] = state[i, S_H]
        state[i, S_H] = h


def mixed_friction(tables: list, films: list, stage_rows: list[np.ndarray], *, every: int = 1,
                   irreversible: bool = False, info: dict | None = None) -> FrictionSetup:
    """The mixed law with its 1D Reynolds stage for tools with friction tables ``tables``, the
    sheets' film tables ``films`` (:class:`formsim.lubrication.film.FilmTable`) and per-tool
    stage rows (:func:`formsim.lubrication.stage.stage_params`: viscosity, Sq, gamma, applied
    film, relaxation, squeeze); solve every ``every`` steps; ``irreversible`` flattening.

    Initial state of every point: the film of the undeformed sheet (lowest table pressure,
    strain 0; scheme 3.1 h_ini, from the first tool's table); its lowest contact level the top
    of the sheet's heights (not yet flattened)."""
    rows = [pack_table(t, f, {H_FLATTEN: 1.0 if irreversible else 0.0})
            for t, f in zip(tables, films)]
    state0 = np.zeros(N_STATE)
    state0[S_H] = state0[S_H_PREV] = float(film_thickness(films[0], tables[0].s_mm[0, 0], 0.0)[0])
    state0[S_LEVEL] = max(f.z_max for f in films)
    state0[S_EPS] = -1.0   # no film evaluated yet
    state0[S_TOOL] = 0.0
    stage = Stage(reynolds_1d_stage, np.ascontiguousarray(np.vstack(stage_rows)),
                  stage_settings(every), reynolds_stage_outputs(), STAGE_COUNTERS)
    return FrictionSetup(mixed_law, stack_rows(rows), state0, OUTPUTS, "mixed", info or {},
                         TABLE_COUNTERS, stage)


def mixed_setup(scenario: Any, tools: Any) -> FrictionSetup:
    """``[friction] model = "mixed"``: tables of the tools' tribosystems plus the lubricant.

    Viscosity and density: the scenario's ``[lubricant] card`` (else the tribosystem's
    lubricant); applied film h_applied = amount_g_m2 / density. ``[friction] flow_factors``:
    the composite Sq of the tribosystem's surfaces in the averaged Reynolds equation, else Sq = 0
    (Phi_p = I, Phi_s = 0, the thesis' forming runs). ``[friction] flattening``,
    ``reynolds_every``, ``p_lub_relaxation``, ``squeeze`` (:func:`mixed_friction`).
    """
    from formsim.config import load_card
    from formsim.config.lubricant import LubricantCard

    paths = tool_tribosystems(scenario, tools)
    tribos, tables = load_tables(paths)
    fr = scenario.friction
    lub_ref = scenario.lubricant
    stage_rows = []
    lubricants = []
    for tribo in tribos:
        lub = (load_card(lub_ref.card, LubricantCard).lubricant if lub_ref is not None
               else tribo.lubricant)
        amount = lub_ref.amount_g_m2 if lub_ref is not None else 0.0
        h_applied = lub.film_thickness_mm(amount)
        sq = composite_sq_mm(tribo.plough_sheet_mm, tribo.plough_tool_mm) if fr.flow_factors else 0.0
        stage_rows.append(stage_params(lub.viscosity_MPa_s, sq, h_applied,
                                       relaxation=fr.p_lub_relaxation, squeeze=fr.squeeze))
        lubricants.append({"lubricant": lub.name, "viscosity_MPa_s": lub.viscosity_MPa_s,
                           "amount_g_m2": amount, "h_applied_mm": h_applied, "sq_mm": sq})
    names = [t.name for t in tools]
    info = table_info(paths, tables, names)
    info.update(lubrication=dict(zip(names, lubricants)), reynolds_every=fr.reynolds_every,
                p_lub_relaxation=fr.p_lub_relaxation, squeeze=fr.squeeze,
                flow_factors=fr.flow_factors, flattening=fr.flattening)
    return mixed_friction(tables, [tribo.film for tribo in tribos], stage_rows,
                          every=fr.reynolds_every, irreversible=fr.flattening == "irreversible",
                          info=info)

"""Running a scenario: the chunk loop with progress, outputs, checkpoints, resume and health checks.

``run_scenario(card, out_dir)`` builds the top-hat (:mod:`formsim.solver.tophat`), advances it
in jitted chunks and between chunks writes (all through :mod:`formsim.output`, atomically):

- ``history.csv`` one row per chunk of ``[output] history_mm`` punch travel (default one
  element length); forces are the means over the chunk, energies the values at its end;
- ``sheet.pvd`` + ``sheet_NNNN.vtu`` the sheet as a band of its real thickness with the point
  fields of :data:`SHEET_FIELDS`; ``tools.pvd`` + ``tools_NNNN.vtu`` the tool profiles as lines;
- ``checkpoint.npz`` every ``checkpoint_every_frames`` frames and on SIGINT/SIGTERM;
- ``summary.json`` at the end (also after an interruption or a numerical failure, with
  ``"complete": false``) and ``force_displacement.png``.

Resume: ``resume=True`` continues from ``checkpoint.npz``; chunks and time steps after the
checkpoint are the same as in an uninterrupted run, so the results are bit-identical.

Provenance: ``summary.json`` records ``provenance = {formsim_source_hash, inputs_hash}``
(:func:`formsim.jit.source_hash`, :func:`formsim.config.core.inputs_hash`: the card with its
overrides and the contents of every card and file it references). A checkpoint is only taken
for the same pair, and :func:`finished_summary` (used by sweeps and studies to skip finished
runs) only accepts a finished run of the same pair: results of older code or of edited model
cards are never reused.

Health (warnings in the summary and on stderr, bounds in :data:`BOUNDS`): energy-balance error,
kinetic/internal energy ratio after the ramp, penetration / thickness, added mass, friction
kernel counters. NaN/inf in the state stops the run: the last good state is written as a
frame and a checkpoint, the summary says ``"status": "nonfinite"``.
"""
from __future__ import annotations

import math
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable

import numpy as np

from formsim import output
from formsim.config import ConfigError, load_card, to_dict
from formsim.config.core import inputs_hash
from formsim.config.scenario import ScenarioCard
from formsim.friction.kernel import (COUNT_LUB_NODES, COUNT_LUB_UNRESOLVED, COUNT_PLUB_CAPPED,
                                     COUNT_TABLE_LOOKUPS,
                                     COUNT_TABLE_PRESSURE_CLAMP, COUNT_TABLE_PRESSURE_LOW,
                                     COUNT_TABLE_STRAIN_CLAMP, OUT_ALPHA, OUT_H, OUT_MU,
                                     OUT_P_LUB, OUT_REGIME, OUT_TAU_LUB, OUT_TAU_SOL,
                                     REGIME_MIXED, REGIME_STARVED)
from formsim.solver.shell import EL_T, PT_EPS_P, PT_SXX
from formsim.solver.state import (EN_CONTACT, EN_DAMPING, EN_EXTERNAL, EN_FRICTION, EN_INTERNAL,
                                  EN_KINETIC, MON_MAX_PEN, STATUS_NONFINITE, STATUS_STROKE_DONE,
                                  TS_UX, TS_UZ, State)
from formsim.solver.tools import SEG_ZONE, sample
from formsim.solver.tophat import BLANKHOLDER, HALF, PUNCH, TophatRun, build_tophat

#: health bounds; a warning is issued when a monitored value leaves its bound
BOUNDS = {
    "energy_error": 0.01,             # |W_ext - sum of energies| / W_ext
    "kinetic_to_internal": 0.05,      # during the draw, after the punch ramp
    "penetration_to_thickness": 0.02,
    "added_mass_fraction": 0.05,
    "table_low_pressure_fraction": 0.05,   # of the table lookups: friction of 0.05 MPa used below it
    # mixed friction: warn when more than this share of the lubricated (pocket-filled) nodes of
    # the Reynolds solves sit in zones of one or two nodes (2.0 g/m^2 at 25 kN: 74 % on the
    # 1.25 mm mesh, 47 % on 0.5 mm) and the unstarved_fraction of the contact samples is above
    # the second bound (0.6 g/m^2, starved: 0.4 %; 2.0 g/m^2: 5.4 %). Both ratios are
    # independent of [friction] reynolds_every (solve-call counts over solve-call counts,
    # history samples over history samples).
    "unresolved_lubrication_fraction": 0.6,
    "unstarved_contact_fraction": 0.01,
}

HISTORY_COLUMNS = ("time_s", "time_sim_s", "step", "punch_displacement_mm", "punch_force_N",
                   "blankholder_force_N", "blankholder_displacement_mm", "kinetic_energy_Nmm",
                   "internal_energy_Nmm", "contact_energy_Nmm", "friction_energy_Nmm",
                   "damping_energy_Nmm", "external_work_Nmm", "energy_error",
                   "kinetic_to_internal", "max_penetration_to_thickness")

SHEET_FIELDS = ("thickness_mm", "eps_eq_top", "eps_eq_bottom", "sigma_xx_top_MPa",
                "sigma_xx_bottom_MPa", "p_nom_top_MPa", "p_nom_bottom_MPa", "mu_top", "mu_bottom",
                "slip_speed_top_mm_s", "slip_speed_bottom_mm_s", "p_lub_top_MPa",
                "p_lub_bottom_MPa", "h_top_um", "h_bottom_um", "alpha_top", "alpha_bottom",
                "regime_top", "regime_bottom", "tau_sol_top_MPa", "tau_sol_bottom_MPa",
                "tau_lub_top_MPa", "tau_lub_bottom_MPa", "s_mm")

CHECKPOINT = "checkpoint.npz"
EXIT_CODES = {"complete": 0, "max_steps": 0, "nonfinite": 1, "interrupted": 130}


@dataclass
class _Trackers:
    """Quantities over the run that are not in the state (checkpointed in the metadata)."""

    chunk: int = 0
    frames: int = 0
    max_punch_force_N: float = 0.0
    max_kinetic_to_internal: float = 0.0
    max_penetration_to_thickness: float = 0.0
    wall_time_s: float = 0.0
    history_time_s: float = -1.0
    max_p_lub_MPa: float = 0.0        # sampled at every history row
    contact_samples: int = 0          # contact points summed over the history rows
    lubricated_samples: int = 0       # of those, in the mixed regime (p_lub carried)
    unstarved_samples: int = 0        # of those, not starved (mixed model: pockets filled)


@dataclass
class _Signals:
    """SIGINT/SIGTERM set a flag; the loop stops cleanly after the current chunk."""

    received: list = field(default_factory=list)
    previous: dict = field(default_factory=dict)

    def install(self) -> None:
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                self.previous[sig] = signal.signal(sig, self._handler)
            except ValueError:  # not in the main thread (e.g. a worker): no handlers
                return

    def _handler(self, signum, frame) -> None:
        self.received.append(signum)

    def restore(self) -> None:
        for sig, handler in self.previous.items():
            signal.signal(sig, handler)


def _node_average(values_el: np.ndarray) -> np.ndarray:
    """Element values (n_el,) to nodes (n,): mean of the adjacent elements."""
    v = np.empty(values_el.size + 1)
    v[0], v[-1] = values_el[0], values_el[-1]
    v[1:-1] = 0.5 * (values_el[:-1] + values_el[1:])
    return v


def sheet_fields(run: TophatRun) -> dict[str, np.ndarray]:
    """Point fields (n,) of the sheet nodes (names with units; face 0 = top, 1 = bottom)."""
    s = run.sim.state
    fields = {
        "thickness_mm": _node_average(s.el[:, EL_T]),
        "eps_eq_top": _node_average(s.pts[:, -1, PT_EPS_P]),
        "eps_eq_bottom": _node_average(s.pts[:, 0, PT_EPS_P]),
        "sigma_xx_top_MPa": _node_average(s.pts[:, -1, PT_SXX]),
        "sigma_xx_bottom_MPa": _node_average(s.pts[:, 0, PT_SXX]),
        "s_mm": s.s_coord[0].copy(),
    }
    for face, name in ((0, "top"), (1, "bottom")):
        fields[f"p_nom_{name}_MPa"] = s.p_nom[face].copy()
        fields[f"mu_{name}"] = s.fout[face, :, OUT_MU].copy()
        fields[f"slip_speed_{name}_mm_s"] = s.v_slide[face].copy()
        fields[f"p_lub_{name}_MPa"] = s.fout[face, :, OUT_P_LUB].copy()
        fields[f"h_{name}_um"] = 1e3 * s.fout[face, :, OUT_H]
        fields[f"alpha_{name}"] = s.fout[face, :, OUT_ALPHA].copy()
        fields[f"regime_{name}"] = s.fout[face, :, OUT_REGIME].copy()
        fields[f"tau_sol_{name}_MPa"] = s.fout[face, :, OUT_TAU_SOL].copy()
        fields[f"tau_lub_{name}_MPa"] = s.fout[face, :, OUT_TAU_LUB].copy()
    return fields


def _band(run: TophatRun) -> tuple[np.ndarray, np.ndarray]:
    """Points (2n, 3) of the bottom and top faces (x, 0, z) [mm] and quads (n_el, 4)."""
    s = run.sim.state
    psi = run.sim.model.psi0 + s.th
    h = 0.5 * _node_average(s.el[:, EL_T])
    d = np.column_stack([-np.sin(psi), np.cos(psi)])
    bottom = s.x - h[:, None] * d
    top = s.x + h[:, None] * d
    n = s.x.shape[0]
    pts = np.zeros((2 * n, 3))
    pts[:n, 0], pts[:n, 2] = bottom[:, 0], bottom[:, 1]
    pts[n:, 0], pts[n:, 2] = top[:, 0], top[:, 1]
    i = np.arange(n - 1)
    quads = np.column_stack([i, i + 1, n + i + 1, n + i])
    return pts, quads


def _write_frame(run: TophatRun, sheet: output.VtkSeries, tools: output.VtkSeries,
                 time_s: float) -> None:
    pts, quads = _band(run)
    fields = sheet_fields(run)
    sheet.add_frame(time_s, pts, [("quad", quads)],
                    point_data={k: np.concatenate([v, v]) for k, v in fields.items()})
    s = run.sim.state
    blocks, points = [], []
    offset = 0
    for k, tool in enumerate(run.sim.problem.tools):
        p = sample(tool, step_mm=0.5) + s.tool[k, TS_UX:TS_UZ + 1]
        points.append(np.column_stack([p[:, 0], np.zeros(len(p)), p[:, 1]]))
        idx = np.arange(offset, offset + len(p))
        blocks.append(np.column_stack([idx[:-1], idx[1:]]))
        offset += len(p)
    tool_id = np.concatenate([np.full(len(p), k, dtype=np.float64) for k, p in enumerate(points)])
    tools.add_frame(time_s, np.vstack(points), [("line", np.vstack(blocks))],
                    point_data={"tool_id": tool_id})


def friction_zones(run: TophatRun) -> dict[str, dict]:
    """Per named tool zone: mean mu [-], p_nom [MPa] and p_lub [MPa] of its contact points now.

    A contact point belongs to the zone of the tool segment nearest to it (recomputed here
    from the final geometry).
    """
    from formsim.solver.contact import _closest_point

    s = run.sim.state
    seg = run.sim.model.seg
    zones = run.sim.zones
    acc: dict[str, list] = {}
    for face in range(2):
        for i in np.nonzero(s.tool_id[face] >= 0)[0]:
            T = s.tool_id[face, i]
            p = s.x[i] + s.rvec[face, i] - s.tool[T, TS_UX:TS_UZ + 1]
            best, zone = math.inf, None
            for k in np.nonzero(seg[:, 1] == T)[0]:
                dist = _closest_point(seg, k, p[0], p[1])[4]
                if dist < best:
                    best, zone = dist, zones[int(seg[k, SEG_ZONE])]
            acc.setdefault(zone, []).append((s.fout[face, i, OUT_MU], s.p_nom[face, i],
                                             s.fout[face, i, OUT_P_LUB]))
    return {z: {"mean_mu": float(np.mean([a for a, _, _ in v])),
                "mean_p_nom_MPa": float(np.mean([b for _, b, _ in v])),
                "mean_p_lub_MPa": float(np.mean([c for _, _, c in v])), "points": len(v)}
            for z, v in sorted(acc.items())}


def _history_row(run: TophatRun, punch_force: float, bh_force: float) -> dict:
    sim = run.sim
    e = sim.state.energy
    t = run.card.sheet.thickness_mm
    whole = 1.0 / HALF
    return {
        "time_s": sim.time_phys_s, "time_sim_s": sim.time_s, "step": sim.steps,
        "punch_displacement_mm": -(sim.state.tool[PUNCH, TS_UZ] - t),
        "punch_force_N": punch_force, "blankholder_force_N": bh_force,
        "blankholder_displacement_mm": -(sim.state.tool[BLANKHOLDER, TS_UZ] - t),
        "kinetic_energy_Nmm": whole * e[EN_KINETIC], "internal_energy_Nmm": whole * e[EN_INTERNAL],
        "contact_energy_Nmm": whole * e[EN_CONTACT], "friction_energy_Nmm": whole * e[EN_FRICTION],
        "damping_energy_Nmm": whole * e[EN_DAMPING], "external_work_Nmm": whole * e[EN_EXTERNAL],
        "energy_error": sim.energy_error(),
        "kinetic_to_internal": e[EN_KINETIC] / e[EN_INTERNAL] if e[EN_INTERNAL] > 0 else 0.0,
        "max_penetration_to_thickness": float(sim.state.monitor[MON_MAX_PEN]),
    }


def _load_card(scenario_path, overrides, friction) -> ScenarioCard:
    extra = [("friction.model", friction)] if friction else []
    return load_card(scenario_path, ScenarioCard, list(overrides) + extra)


def _provenance(card: ScenarioCard, scenario_path) -> dict:
    from formsim.jit import source_hash

    return {"formsim_source_hash": source_hash(),
            "inputs_hash": inputs_hash(card, Path(scenario_path).resolve().parent)}


def finished_summary(out_dir, scenario_path, overrides: Iterable = (),
                     friction: str | None = None) -> dict | None:
    """The summary of a complete run in ``out_dir`` of this scenario, overrides and friction
    model made by this formsim source tree, else None (then the run must be (re)done)."""
    summary = output.read_summary(Path(out_dir) / "summary.json")
    if not (summary and summary.get("complete") is True):
        return None
    try:
        card = _load_card(scenario_path, overrides, friction)
    except ConfigError:
        return None
    return summary if summary.get("provenance") == _provenance(card, scenario_path) else None


def _checkpoint_meta(card_id: str, tr: _Trackers) -> dict:
    return {"run_id": card_id, "trackers": dict(tr.__dict__)}


def run_scenario(scenario_path: str | Path, out_dir: str | Path, overrides: Iterable = (),
                 friction: str | None = None, progress: bool = True, resume: bool = False,
                 max_steps: int | None = None) -> dict:
    """Run a scenario card into ``out_dir``; returns the summary (also in summary.json).

    overrides: ``"table.key=value"`` strings (``--set``); friction: overrides
    ``[friction] model``; max_steps: stop after this many steps (overrides
    ``[output] max_steps``; for short smoke runs). The summary's ``status`` is "complete",
    "max_steps", "interrupted" (SIGINT/SIGTERM; resumable) or "nonfinite" (NaN/inf).
    """
    card = _load_card(scenario_path, overrides, friction)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    run = build_tophat(card, scenario_path)
    sim = run.sim
    provenance = _provenance(card, scenario_path)
    card_id = f"{provenance['inputs_hash']}-{provenance['formsim_source_hash']}"   # checkpoint key
    limit = max_steps if max_steps is not None else card.output.max_steps
    history_mm = card.output.history_mm or card.sheet.element_length_mm
    chunk_steps = max(1, int(round(history_mm / (run.punch_speed_sim_mm_s * sim.dt))))
    rows = max(1, run.expected_steps // chunk_steps)
    frame_every = max(1, rows // card.output.frames)
    tr = _Trackers()
    resume_time = None
    if resume:
        arrays, meta = output.load_checkpoint(out / CHECKPOINT)
        if meta.get("run_id") != card_id:
            raise ConfigError(out / CHECKPOINT, "", "", "checkpoint was written for a different "
                              "scenario, overrides, model cards or formsim version; rerun "
                              "without --resume")
        sim.state = State.from_arrays(arrays)
        tr = _Trackers(**meta["trackers"])
        resume_time = tr.history_time_s
    history = output.HistoryWriter(out / "history.csv", HISTORY_COLUMNS, resume_after_time=resume_time)
    sheet_vtk = output.VtkSeries(out, "sheet", resume_after_time=resume_time)
    tools_vtk = output.VtkSeries(out, "tools", resume_after_time=resume_time)
    if not resume:
        _write_frame(run, sheet_vtk, tools_vtk, sim.time_phys_s)
    signals = _Signals()
    signals.install()
    bar = _progress(progress, run.expected_steps, sim.steps)
    start = time.perf_counter() - tr.wall_time_s
    status_name = "complete"
    last_good = sim.state.copy()
    try:
        while True:
            sim.update_time_step()
            steps = chunk_steps if limit <= 0 else min(chunk_steps, limit - sim.steps)
            if steps <= 0:
                status_name = "max_steps"
                break
            sim.reset_monitor()
            status = sim.run(steps)
            if status == STATUS_NONFINITE or not sim.state.is_finite():
                status_name = "nonfinite"
                break
            tr.chunk += 1
            forces = sim.mean_tool_force_z() / HALF
            punch_force, bh_force = float(forces[PUNCH]), float(forces[BLANKHOLDER])
            row = _history_row(run, punch_force, bh_force)
            history.append(row)
            tr.history_time_s = row["time_s"]
            disp = row["punch_displacement_mm"]
            tr.max_punch_force_N = max(tr.max_punch_force_N, punch_force)
            tr.max_penetration_to_thickness = max(tr.max_penetration_to_thickness,
                                                  row["max_penetration_to_thickness"])
            _track_lubrication(sim.state, tr)
            if disp > card.process.ramp_mm:
                tr.max_kinetic_to_internal = max(tr.max_kinetic_to_internal, row["kinetic_to_internal"])
            bar.update(disp, punch_force, sim.steps)
            done = status == STATUS_STROKE_DONE
            stop = bool(signals.received)
            periodic = tr.chunk % frame_every == 0
            if periodic or done or stop:
                _write_frame(run, sheet_vtk, tools_vtk, sim.time_phys_s)
                tr.frames += 1
            tr.wall_time_s = time.perf_counter() - start
            if done:
                break
            if stop or periodic and tr.frames % card.output.checkpoint_every_frames == 0:
                output.save_checkpoint(out / CHECKPOINT, sim.state.arrays(),
                                       _checkpoint_meta(card_id, tr))
            if stop:
                status_name = "interrupted"
                break
            last_good = sim.state.copy()
    finally:
        signals.restore()
        bar.close()
        history.close()
    tr.wall_time_s = time.perf_counter() - start
    if status_name == "nonfinite":
        sim.state = last_good
        if not sheet_vtk.frames or sim.time_phys_s > sheet_vtk.frames[-1][0]:
            _write_frame(run, sheet_vtk, tools_vtk, sim.time_phys_s)
    summary = _summary(run, tr, status_name, out)
    summary["provenance"] = provenance
    output.write_summary(out / "summary.json", summary)
    for w in summary["warnings"]:
        print(f"formsim: warning: {w}", file=sys.stderr)
    return summary


def _track_lubrication(state: State, tr: _Trackers) -> None:
    """Running maximum of p_lub [MPa] and the counts behind the lubricated fraction."""
    tr.max_p_lub_MPa = max(tr.max_p_lub_MPa, float(state.fout[:, :, OUT_P_LUB].max()))
    tr.contact_samples += int(np.count_nonzero(state.tool_id >= 0))
    regime = state.fout[:, :, OUT_REGIME]
    tr.lubricated_samples += int(np.count_nonzero(regime == REGIME_MIXED))
    tr.unstarved_samples += int(np.count_nonzero((state.tool_id >= 0) & (regime != REGIME_STARVED)))


def _summary(run: TophatRun, tr: _Trackers, status: str, out: Path) -> dict:
    sim, card = run.sim, run.card
    hist = output.read_history(out / "history.csv")
    disp, force = hist["punch_displacement_mm"], hist["punch_force_N"]
    stroke = card.process.stroke_mm
    last_third = disp >= stroke * 2.0 / 3.0
    window = (disp >= 0.6 * stroke)
    steady = float(np.mean(force[last_third])) if last_third.any() else math.nan
    plateau = (float(np.std(force[window]) / np.mean(force[window]))
               if window.sum() > 2 else math.nan)
    if len(disp):
        output.plots.plot_force_displacement({card.friction.model: (disp, force)},
                                             out / "force_displacement.png",
                                             title=f"{card.name}: punch force (whole strip)")
    counters = sim.state.counters
    summary = {
        "complete": status == "complete",
        "status": status,
        "stroke_mm": float(disp[-1]) if len(disp) else 0.0,
        "steady_punch_force_N": steady,
        "plateau_rel_std": plateau,
        "max_punch_force_N": tr.max_punch_force_N,
        "energy_error": sim.energy_error(),
        "max_kinetic_to_internal": tr.max_kinetic_to_internal,
        "max_penetration_to_thickness": tr.max_penetration_to_thickness,
        "added_mass_fraction": sim.added_mass_fraction,
        "wall_time_s": tr.wall_time_s,
        "steps": sim.steps,
        "elements": int(sim.state.el.shape[0]),
        "friction_model": sim.problem.friction.name,
        "friction_info": sim.problem.friction.info,
        "friction_zones": friction_zones(run),
        "max_p_lub_MPa": tr.max_p_lub_MPa,
        "lubricated_fraction": (tr.lubricated_samples / tr.contact_samples
                                if tr.contact_samples else 0.0),
        "unstarved_fraction": (tr.unstarved_samples / tr.contact_samples
                               if tr.contact_samples else 0.0),
        "counters": {"table_pressure_clamps": int(counters[COUNT_TABLE_PRESSURE_CLAMP]),
                     "table_strain_clamps": int(counters[COUNT_TABLE_STRAIN_CLAMP]),
                     "p_lub_capped": int(counters[COUNT_PLUB_CAPPED]),
                     "table_low_pressure_clamps": int(counters[COUNT_TABLE_PRESSURE_LOW]),
                     "table_lookups": int(counters[COUNT_TABLE_LOOKUPS]),
                     "lubricated_nodes": int(counters[COUNT_LUB_NODES]),
                     "lubricated_nodes_unresolved": int(counters[COUNT_LUB_UNRESOLVED])},
        "time_step_s": sim.dt,
        "speed_scale": card.numerics.speed_scale,
        "punch_speed_sim_mm_s": run.punch_speed_sim_mm_s,
        "physical_time_s": sim.time_phys_s,
        "bounds": BOUNDS,
        "scenario": to_dict(card),
    }
    summary["warnings"] = _warnings(summary)
    return summary


def _warnings(s: dict) -> list[str]:
    w = []
    if abs(s["energy_error"]) > BOUNDS["energy_error"]:
        w.append(f"energy balance error {s['energy_error']:.3g} exceeds {BOUNDS['energy_error']}")
    if s["max_kinetic_to_internal"] > BOUNDS["kinetic_to_internal"]:
        w.append(f"kinetic/internal energy {s['max_kinetic_to_internal']:.3g} exceeds "
                 f"{BOUNDS['kinetic_to_internal']} after the ramp (lower numerics.speed_scale)")
    if s["max_penetration_to_thickness"] > BOUNDS["penetration_to_thickness"]:
        w.append(f"penetration {s['max_penetration_to_thickness']:.3g} t exceeds "
                 f"{BOUNDS['penetration_to_thickness']} t (raise numerics.penalty_scale)")
    if s["added_mass_fraction"] > BOUNDS["added_mass_fraction"]:
        w.append(f"mass scaling added {s['added_mass_fraction']:.3g} of the mass "
                 f"(bound {BOUNDS['added_mass_fraction']})")
    c = s["counters"]
    for key in ("table_pressure_clamps", "table_strain_clamps", "p_lub_capped"):
        if c.get(key):
            w.append(f"friction kernel counter {key} = {c[key]} of {c.get('table_lookups', 0)} "
                     "table lookups (table range or p_lub cap reached)")
    low = c.get("table_low_pressure_clamps", 0)
    if low and low > BOUNDS["table_low_pressure_fraction"] * max(c.get("table_lookups", 0), 1):
        w.append(f"friction kernel counter table_low_pressure_clamps = {low} of "
                 f"{c['table_lookups']} table lookups (more than "
                 f"{BOUNDS['table_low_pressure_fraction']:.0%}): friction at contact pressures "
                 "below the table's lowest pressure is taken from that pressure")
    n_lub = c.get("lubricated_nodes", 0)
    unresolved = c.get("lubricated_nodes_unresolved", 0)
    if (s.get("unstarved_fraction", 0.0) > BOUNDS["unstarved_contact_fraction"]
            and unresolved > BOUNDS["unresolved_lubrication_fraction"] * n_lub):
        w.append(f"mixed friction: {unresolved / n_lub:.0%} of the lubricated contact nodes were in "
                 "zones of one or two nodes, too short for a lubricant pressure (refine "
                 "sheet.element_length_mm; 0.5 mm resolves the 4 mm die shoulder)")
    if s["status"] == "nonfinite":
        w.append("NaN/inf in the solution: run stopped, last good state written "
                 "(lower numerics.dt_safety or numerics.speed_scale)")
    return w


class _progress:
    """tqdm bar over the expected steps (ETA) showing stroke, punch force and steps/s."""

    def __init__(self, enabled: bool, total_steps: int, done_steps: int):
        self.bar = None
        self.last = done_steps
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=total_steps, initial=done_steps, unit="step", file=sys.stderr,
                            bar_format="{l_bar}{bar}| {elapsed}<{remaining}{postfix}")

    def update(self, disp_mm: float, force_N: float, steps: int) -> None:
        if self.bar is None:
            return
        self.bar.update(max(0, steps - self.last))
        self.last = steps
        self.bar.set_postfix_str(f"stroke {max(disp_mm, 0.0):.1f} mm, F {force_N / 1e3:.2f} kN, "
                                 f"{self.bar.format_dict['rate'] or 0:.0f} steps/s", refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()

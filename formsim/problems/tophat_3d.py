"""The top-hat strip drawing in 3D shells, from the strip's scenario card (Hol 2013, section 5.2).

Two models of the 300 x 25 x 0.8 mm strip, both on the strip's tools
(:func:`formsim.problems.tophat_strip.tophat_profiles`) extruded across the width:

- ``plane_strain``: the half strip (symmetry plane x = 0) over the full width, with the width
  displacement and the rotation about x held at both width edges (y = 0 and y = b; with one
  element across, every node): the plane-strain limit that must reproduce the strip solver.
  The model carries half of the strip's forces;
- ``quarter``: the thesis' model (section 5.2.1): half length and half width with two symmetry
  planes (x = 0: u_x and the rotations about y and z held; y = 0: u_y and the rotations about
  x and z held) and a free edge at y = b / 2, where anticlastic bending lowers the contact
  pressure (Figure 5.3, area A3). The model carries a quarter of the forces.

Everything else follows the strip's builder (:func:`formsim.problems.tophat_strip.build_tophat`)
and the same card: the mid-surface starts at z = t / 2 on the die, the punch (bottom on the
sheet's top face) moves down at speed_scale x the physical speed after ``closing_steps``
steps of blankholder closing, with the smooth velocity ramp over ``ramp_mm``; the
blankholder is a rigid body of ``blankholder_mass_factor`` x the modelled sheet mass under the
modelled share of the card's force, with a dashpot of ``blankholder_damping`` x critical on
its contact springs. The 3D model is the card's ``[shell]`` table
(:class:`formsim.config.scenario.ShellCard`). Friction: the card's law per point (coulomb or
table, :mod:`formsim.friction.law`, per-tool settings of ``[tools.<name>]``); a ``mixed`` card
is refused (by the card check, and here for cards built in code) until the lubrication stage
runs on shell patches.

The registered problem ``top-hat 3D`` (:func:`build`; ``formsim run scenarios/tophat3d.toml``):
:class:`Tophat3DRun` is its :class:`formsim.problems.base.FormingRun`, with the strip's
history columns, measures and range check (the flange end pulled out of the clamp) and three
VTK series (:mod:`formsim.post.shell`: the shell mesh, every contact point, the tools).
:func:`advance` and :func:`summary` are a bare run loop without files (tests,
tools/bench_shell.py, tools/shell_plane_strain.py).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from formsim.config import ConfigError
from formsim.config.scenario import SHELL_MODELS, ScenarioCard, ShellCard
from formsim.friction.law import friction_setup
from formsim.material import load_material
from formsim.output.vtk import Frame
from formsim.post import shell as shell_post
from formsim.post.summary import energy_columns
from formsim.problems.base import FormingRun, steady_measures
from formsim.problems.tophat_strip import HISTORY_COLUMNS as STRIP_HISTORY_COLUMNS
from formsim.problems.tophat_strip import TOOL_NAMES, ToolLayout, layout_of, tophat_profiles
from formsim.solver.explicit.slots import STATUS_NONFINITE, STATUS_STROKE_DONE
from formsim.solver.shell import mesh as shell_mesh
from formsim.solver.shell.driver import ShellNumerics, ShellProblem, ShellSimulation
from formsim.solver.shell.tools import Tool3D

PUNCH, DIE, BLANKHOLDER = 0, 1, 2
MODELS = {"plane_strain": 0.5, "quarter": 0.25}   # model -> share of the whole strip it carries
assert set(MODELS) == set(SHELL_MODELS)
#: the strip's history columns and the draw-in at the free edge (quarter) / far edge
HISTORY_COLUMNS = STRIP_HISTORY_COLUMNS + ("draw_in_edge_mm",)


class Tophat3DRun(FormingRun):
    """A built 3D top-hat: the ShellSimulation, its tools and its measures (the run protocol,
    :class:`formsim.problems.base.FormingRun`).

    shell: the 3D model (:class:`formsim.config.scenario.ShellCard`); share: fraction of the
    whole strip the model carries (forces and energies are divided by it for the whole strip);
    width_mm: modelled width; punch_speed_sim_mm_s, t_punch_start_s, t_ramp_s as the strip's;
    expected_steps: estimate for the full stroke; end_nodes: the nodes of the flange end
    (x = length / 2) from y = 0 to the modelled width; history: rows of :func:`advance`.
    """

    history_columns = HISTORY_COLUMNS

    def __init__(self, card: ScenarioCard, shell: ShellCard, sim: ShellSimulation,
                 geometry: ToolLayout, share: float, width_mm: float, punch_speed_sim_mm_s: float,
                 t_punch_start_s: float, t_ramp_s: float, expected_steps: int,
                 end_nodes: np.ndarray):
        self.card, self.shell, self.sim, self.geometry = card, shell, sim, geometry
        self.share, self.width_mm = share, width_mm
        self.punch_speed_sim_mm_s = self.stroke_speed_sim_mm_s = punch_speed_sim_mm_s
        self.t_punch_start_s, self.t_ramp_s = t_punch_start_s, t_ramp_s
        self.expected_steps = expected_steps
        self.end_nodes = end_nodes
        self.x_end0 = float(sim.problem.mesh.x[end_nodes[0], 0])
        self.history: dict = {}

    def punch_displacement_mm(self) -> float:
        """Punch travel from its start on the sheet [mm]."""
        return -(self.sim.tool_position(PUNCH)[2] - self.card.sheet.thickness_mm)

    def draw_in_mm(self) -> tuple[float, float]:
        """Draw-in of the flange end [mm] (x_end(0) - x_end(t)) at y = 0 (the quarter's
        symmetry plane, the strip's centre line) and at the modelled width's far edge (the
        quarter's free edge)."""
        x = self.sim.state.x[self.end_nodes, 0]
        return self.x_end0 - float(x[0]), self.x_end0 - float(x[-1])

    def history_row(self) -> dict:
        """One row at the end of the chunk just run: forces are the chunk means, energies the
        values now, all for the whole strip (the model's divided by its share)."""
        sim = self.sim
        whole = 1.0 / self.share
        forces = sim.mean_tool_force_z() * whole
        t = self.card.sheet.thickness_mm
        centre, edge = self.draw_in_mm()
        return {"time_s": sim.time_phys_s, "time_sim_s": sim.time_s, "step": sim.steps,
                "punch_displacement_mm": self.punch_displacement_mm(),
                "punch_force_N": float(forces[PUNCH]),
                "blankholder_force_N": float(forces[BLANKHOLDER]),
                "blankholder_displacement_mm": -(sim.tool_position(BLANKHOLDER)[2] - t),
                **energy_columns(sim, whole), "draw_in_mm": centre, "draw_in_edge_mm": edge}

    def progress(self, row: dict) -> tuple[float, float]:
        return row["punch_displacement_mm"], row["punch_force_N"]

    def frames(self) -> dict[str, Frame]:
        """``sheet`` (the shell mesh), ``contact`` (every contact point) and ``tools``
        (:mod:`formsim.post.shell`)."""
        return {"sheet": shell_post.sheet_frame(self.sim, self.card.sheet.thickness_mm),
                "contact": shell_post.contact_frame(self.sim),
                "tools": shell_post.tools_frame(self.sim, self.width_mm)}

    def measures(self, history: dict[str, np.ndarray]) -> dict:
        """The strip's measures (steady punch force, its largest, draw-in at the centre line,
        minimum thickness and largest thinning) with the draw-in at the far edge, the model
        and the mesh."""
        disp, force = history["punch_displacement_mm"], history["punch_force_N"]
        thickness = shell_post.nodal_thickness(self.sim)
        t0 = self.card.sheet.thickness_mm
        centre, edge = self.draw_in_mm()
        return {"stroke_mm": float(disp[-1]) if len(disp) else 0.0,
                **steady_measures(disp, force, self.card.process.stroke_mm, "punch"),
                "max_punch_force_N": float(force.max()) if len(force) else 0.0,
                "draw_in_mm": centre, "draw_in_edge_mm": edge,
                "min_thickness_mm": float(thickness.min()),
                "max_thinning": float(1.0 - thickness.min() / t0),
                "shell_model": self.shell.model, "modelled_share": self.share,
                "elements": int(self.sim.state.el.shape[0]),
                "contact_points_per_face": int(self.sim.state.p_nom.shape[1]),
                "punch_speed_sim_mm_s": self.punch_speed_sim_mm_s}

    def clamp_end_x_mm(self) -> float:
        """x [mm] of the inner end of the clamp (:meth:`formsim.problems.tophat_strip.
        TophatStripRun.clamp_end_x_mm`)."""
        g = self.geometry
        return g.die_opening_x + max(g.die_radius, g.edge_radius)

    def check(self, row: dict) -> str | None:
        """As the strip's (:meth:`formsim.problems.tophat_strip.TophatStripRun.check`): the
        flange end has left the clamp (any node of the flange end inside the inner end of the
        die and blankholder flats), or the punch carried no force over a history row after its
        ramp."""
        travel = row["punch_displacement_mm"]
        x = self.sim.state.x[self.end_nodes, 0]
        x_end, x_clamp = float(x.min()), self.clamp_end_x_mm()
        if x_end < x_clamp:
            return (f"the flange end left the blankholder at {travel:.1f} mm of punch travel: the "
                    f"strip's end (x = {x_end:.2f} mm, draw-in {self.x_end0 - x_end:.1f} mm) "
                    f"passed the inner end of the die and blankholder flats (x = {x_clamp:.2f} "
                    "mm), so the blankholder no longer holds a flange (shorten "
                    "process.stroke_mm or lengthen sheet.length_mm)")
        if travel > self.card.process.ramp_mm and row["punch_force_N"] == 0.0:
            return (f"the sheet left the punch at {travel:.1f} mm of punch travel: no contact with "
                    "the punch over the last history row (the punch no longer forms the sheet)")
        return None

    def contact_flow_stress_MPa(self) -> np.ndarray:
        """The sheet's flow stress [MPa] at each contact point of both faces, (2, n_pts), at the
        face's plastic strain there and the quasi-static rate 1e-3 1/s (as the strip's)."""
        return self.sim.problem.material.hardening.flow_stress(self.sim.state.eps_face, 1e-3)


def build(card: ScenarioCard, card_path: str | Path = "<scenario>") -> Tophat3DRun:
    """The registered builder (:data:`formsim.problems.PROBLEMS` ``top-hat 3D``): the card's
    ``[shell]`` model (default :class:`~formsim.config.scenario.ShellCard`)."""
    return build_tophat_3d(card, card.shell or ShellCard(), card_path)


def build_tophat_3d(card: ScenarioCard, shell: ShellCard | None = None,
                    card_path: str | Path = "<scenario>") -> Tophat3DRun:
    """The 3D top-hat of ``card`` (a validated ScenarioCard of any top-hat problem) in the 3D
    model ``shell`` (default: the card's ``[shell]``, else :class:`ShellCard`'s defaults)."""
    shell = shell or card.shell or ShellCard()
    if card.friction.model == "mixed":
        raise ConfigError(card_path, "friction", "model",
                          "\"mixed\" is not available in 3D yet (the lubrication stage runs on the "
                          "strip's 1D contact chains only); use \"coulomb\" or \"table\"")
    sh, pr, nm = card.sheet, card.process, card.numerics
    t = sh.thickness_mm
    share = MODELS[shell.model]
    half_length = 0.5 * sh.length_mm
    if shell.model == "plane_strain":
        width = sh.width_mm
        ny = shell.width_elements or max(1, round(width / sh.element_length_mm))
    else:
        width = 0.5 * sh.width_mm
        ew = shell.element_width_mm or sh.element_length_mm
        ny = max(1, int(math.ceil(width / ew - 1e-9)))
    nx = max(1, int(math.ceil(half_length / sh.element_length_mm - 1e-9)))
    msh = shell_mesh.rectangle(0.0, half_length, 0.0, width, nx, ny, z_mm=0.5 * t)
    n = msh.x.shape[0]
    x, y = msh.x[:, 0], msh.x[:, 1]
    tol = 1e-9 * sh.length_mm
    fix = np.zeros((n, 6), dtype=np.int64)
    sym_x = x < tol
    fix[sym_x, 0] = fix[sym_x, 4] = fix[sym_x, 5] = 1
    edge0 = y < tol
    fix[edge0, 1] = fix[edge0, 3] = fix[edge0, 5] = 1
    if shell.model == "plane_strain":
        edge1 = y > width - tol
        fix[edge1, 1] = fix[edge1, 3] = fix[edge1, 5] = 1
    material = load_material(sh.material)
    geometry = layout_of(card)
    profiles = tophat_profiles(geometry)
    numerics = ShellNumerics(dt_safety=nm.dt_safety, speed_scale=nm.speed_scale,
                             mass_scaling_dt_s=nm.mass_scaling_dt_s,
                             contact_stiffness_MPa_mm=nm.contact_stiffness_MPa_mm,
                             stick_ratio=nm.stick_ratio, contact_damping=nm.contact_damping,
                             rate_filter_steps=nm.rate_filter_steps,
                             contact_points=nm.contact_points,
                             contact_points_v=shell.contact_points_v)
    fr = friction_setup(card.friction.model, card, card.tool_list(), card_path=str(card_path))

    def problem(tools):
        return ShellProblem(msh, t, material, sh.thickness_points, tools, fr, fix=fix,
                            numerics=numerics, temperature_C=pr.temperature_C)

    probe = ShellSimulation(problem([Tool3D(k, profiles[k]) for k in TOOL_NAMES]))
    dt0 = probe.dt0
    m_sheet = float(probe.model.mass[:, 0].sum())
    v_sim = pr.punch_speed_mm_s * nm.speed_scale
    t_close = nm.closing_steps * dt0
    t_ramp = 2.0 * pr.ramp_mm / v_sim
    m_bh = nm.blankholder_mass_factor * m_sheet
    point_area = half_length * width / probe.model.k_c.size
    n_under = geometry.blankholder_width * width / point_area
    k_under = n_under * float(np.mean(probe.model.k_c))
    c_bh = nm.blankholder_damping * 2.0 * math.sqrt(k_under * m_bh)
    if card.tool("blankholder").control == "force":
        blankholder = Tool3D("blankholder", profiles["blankholder"], control="force",
                             offset_mm=(0.0, 0.0, t), force_N=-share * pr.blankholder_force_kN * 1e3,
                             mass_t=m_bh, damping_N_s_mm=c_bh, ramp_start_s=0.0, ramp_s=t_close)
    else:
        blankholder = Tool3D("blankholder", profiles["blankholder"], offset_mm=(0.0, 0.0, t))
    tools = [
        Tool3D("punch", profiles["punch"], control="displacement", offset_mm=(0.0, 0.0, t),
               velocity_mm_s=(0.0, 0.0, -v_sim), stroke_mm=pr.stroke_mm, ramp_start_s=t_close,
               ramp_s=t_ramp),
        Tool3D("die", profiles["die"]),
        blankholder,
    ]
    sim = ShellSimulation(problem(tools))
    t_end = t_close + t_ramp + (pr.stroke_mm - pr.ramp_mm) / v_sim
    end = np.flatnonzero(x > half_length - tol)
    end = end[np.argsort(y[end])]
    return Tophat3DRun(card, shell, sim, geometry, share, width, v_sim, t_close, t_ramp,
                       int(math.ceil(t_end / sim.dt)), end)


def advance(run: Tophat3DRun, max_steps: int | None = None, history_mm: float | None = None,
            stop_at_mm: float | None = None) -> str:
    """Run the stroke in chunks of ``history_mm`` punch travel (default the card's
    ``[output] history_mm`` or one element length), appending rows to ``run.history``.
    Stops at the stroke ("complete"), after max_steps ("max_steps"), at ``stop_at_mm`` of
    punch travel ("stopped") or on NaN/inf ("nonfinite"); returns that status."""
    sim, card = run.sim, run.card
    mm = history_mm or card.output.history_mm or card.sheet.element_length_mm
    chunk = max(1, int(round(mm / (run.punch_speed_sim_mm_s * sim.dt))))
    for name in run.history_columns:
        run.history.setdefault(name, [])
    while True:
        sim.update_time_step()
        steps = chunk if max_steps is None else min(chunk, max_steps - sim.steps)
        if steps <= 0:
            return "max_steps"
        sim.reset_monitor()
        status = sim.run(steps)
        if status == STATUS_NONFINITE or not sim.state.is_finite():
            return "nonfinite"
        for k, v in run.history_row().items():
            run.history[k].append(v)
        if status == STATUS_STROKE_DONE:
            return "complete"
        if stop_at_mm is not None and run.history["punch_displacement_mm"][-1] >= stop_at_mm:
            return "stopped"


def summary(run: Tophat3DRun) -> dict:
    """The steady-state measures of the punch force (:func:`formsim.problems.base.
    steady_measures`, as the strip's summary), the largest KE/IE after the ramp, energy error,
    largest penetration / t."""
    h = {k: np.asarray(v) for k, v in run.history.items()}
    disp = h["punch_displacement_mm"]
    after_ramp = disp > run.card.process.ramp_mm
    return {**steady_measures(disp, h["punch_force_N"], run.card.process.stroke_mm, "punch"),
            "stroke_mm": float(disp[-1]) if disp.size else 0.0,
            "energy_error": run.sim.energy_error(),
            "max_kinetic_to_internal": float(h["kinetic_to_internal"][after_ramp].max())
            if after_ramp.any() else 0.0,
            "max_penetration_to_thickness": float(h["max_penetration_to_thickness"].max()),
            "contact_stiffness_capped": run.sim.contact_stiffness_capped,
            "steps": run.sim.steps}

"""The plane-strain limit of the shell solver (issue 26 item 4): the 3D top-hat strip with the
width displacement held at both edges against the strip solver, same card and element length.

Prints the steady punch force (mean over the last third of the stroke where the steady-state
rule holds, :func:`formsim.problems.base.steady_measures`; whole strip) of the
strip solver's top-hat and of the shell solver's plane-strain model
(:func:`formsim.problems.tophat_3d.build_tophat_3d`), their relative difference, the shell
run's energy error, largest KE/IE and penetration, and the wall times. One numba thread.

Usage (repository root): ``python tools/shell_plane_strain.py [--card scenarios/tophat.toml]
[--bh-kN 10] [--friction coulomb]``.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from formsim.config import load_card  # noqa: E402
from formsim.config.scenario import ScenarioCard, ShellCard  # noqa: E402
from formsim.problems import tophat_3d  # noqa: E402
from formsim.problems.base import steady_measures  # noqa: E402
from formsim.problems.tophat_strip import build_tophat  # noqa: E402

#: the plane-strain limit of the verification: one element across the 25 mm width, 4 x 1
#: contact points per element and face (the strip's 4)
PLANE_STRAIN = ShellCard(model="plane_strain", width_elements=1, contact_points_v=1)


def strip_force(card, card_path) -> tuple[float, float]:
    """(steady force [N], wall [s]) of the strip solver's top-hat."""
    t0 = time.perf_counter()
    run = build_tophat(card, card_path)
    sim = run.sim
    disp, force = [], []
    while True:
        sim.update_time_step()
        sim.reset_monitor()
        status = sim.run(run.chunk_steps(card.sheet.element_length_mm))
        row = run.history_row()
        travel, f = run.progress(row)
        disp.append(travel)
        force.append(f)
        if status != 0:
            break
    steady = steady_measures(np.array(disp), np.array(force), card.process.stroke_mm)[
        "steady_punch_force_N"]
    return steady, time.perf_counter() - t0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--card", default=str(ROOT / "scenarios" / "tophat.toml"))
    parser.add_argument("--bh-kN", type=float, default=10.0)
    parser.add_argument("--friction", default="coulomb")
    args = parser.parse_args()
    numba.set_num_threads(1)
    card = load_card(args.card, ScenarioCard)
    card = dataclasses.replace(
        card, process=dataclasses.replace(card.process, blankholder_force_kN=args.bh_kN),
        friction=dataclasses.replace(card.friction, model=args.friction))
    f_strip, w_strip = strip_force(card, args.card)
    print(f"strip: steady force {f_strip:.1f} N ({w_strip:.0f} s wall)", flush=True)
    t0 = time.perf_counter()
    run = tophat_3d.build_tophat_3d(card, PLANE_STRAIN, args.card)
    status = tophat_3d.advance(run)
    s = tophat_3d.summary(run)
    wall = time.perf_counter() - t0
    print(f"shell plane strain ({status}): steady force {s['steady_punch_force_N']:.1f} N, "
          f"{(s['steady_punch_force_N'] / f_strip - 1) * 100:+.2f} % of the strip's; energy "
          f"error {s['energy_error']:.2e}, max KE/IE {s['max_kinetic_to_internal']:.3f}, "
          f"max penetration / t {s['max_penetration_to_thickness']:.4f} ({wall:.0f} s wall, "
          f"{s['steps']} steps)", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

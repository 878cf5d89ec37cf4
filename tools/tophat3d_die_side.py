"""The die side of the 3D top-hat's blank at one stroke: Hol (2013) Figure 5.3 and its A1-A3 zones.

Reads a finished (or partial) ``formsim run`` folder of the ``top-hat 3D`` problem
(scenarios/tophat3d.toml): its ``contact.pvd`` series (every contact point of both faces,
:func:`formsim.post.shell.contact_frame`), ``history.csv`` (the stroke of each frame, by
interpolating the punch displacement at the frame's time) and ``summary.json`` (zone names,
thickness). The frame nearest to ``--stroke`` (default 55 mm, the thesis' figure) is drawn:

- top: plan view (x along the strip, y across the modelled half width) of the bottom face
  (the die side) from the die opening over the shoulder and 16 mm of the die flat, coloured by mu and by p_nom where the point
  is in contact with the die, grey where it is not (the thesis' grey "no contact" area);
- bottom: across the width (y), per band of contact points, in the die shoulder zone (A2:
  the largest p_nom of the band, where the bent sheet bears on the radius, and the mean mu
  of its points in contact) and on the die flat (A1: mean p_nom and mu); the free edge is at
  the right end (A3: the pressure drop of anticlastic bending).

Writes ``die_side_<stroke>mm.png`` and ``die_side_<stroke>mm.csv`` (the across-width profiles)
into ``--out`` (default the run folder) and prints the edge drop: p_nom of the shoulder at
the edge band over its mean in the inner half of the width.

Why a tool and not a view of every run: the figure belongs to one thesis figure at one stroke
of one problem, and the run's views (formsim.output.views) name no problem; the problem's
``tables`` hook sees only the final state (75 mm), not 55 mm. The frames hold everything the
figure needs, so it can be redrawn from any run folder.

Usage (repository root): ``python tools/tophat3d_die_side.py RUN_DIR [--stroke 55] [--out DIR]``.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from formsim.output.history import read_history  # noqa: E402
from formsim.output.vtk import read_pvd  # noqa: E402

BOTTOM = 1


def frame_at(run_dir: Path, stroke_mm: float) -> tuple[Path, float]:
    """(the contact frame nearest to ``stroke_mm`` of punch travel, its stroke [mm])."""
    hist = read_history(run_dir / "history.csv")
    frames = [(t, f) for t, f in read_pvd(run_dir / "contact.pvd") if (run_dir / f).is_file()]
    if not frames:
        raise SystemExit(f"{run_dir}: no contact frames")
    times = np.array([t for t, _ in frames])
    strokes = np.interp(times, np.concatenate([[0.0], hist["time_s"]]),
                        np.concatenate([[0.0], hist["punch_displacement_mm"]]))
    k = int(np.argmin(np.abs(strokes - stroke_mm)))
    return run_dir / frames[k][1], float(strokes[k])


def die_side(path: Path, zone_names: list[str]) -> dict[str, np.ndarray]:
    """The bottom face's contact points of a contact frame: x, y [mm], p_nom [MPa], mu,
    in contact with the die (bool), zone name per point."""
    import meshio

    mesh = meshio.read(path)
    d = {k: np.asarray(v, dtype=np.float64) for k, v in mesh.point_data.items()}
    bottom = d["face"] == BOTTOM
    zone = d["zone"][bottom].astype(int)
    names = np.array([zone_names[z] if z >= 0 else "" for z in zone])
    in_contact = (d["tool_id"][bottom] >= 0) & np.char.startswith(names, "die")
    return {"x": mesh.points[bottom, 0], "y": mesh.points[bottom, 1], "p_nom": d["p_nom_MPa"][bottom],
            "mu": d["mu"][bottom], "contact": in_contact, "zone": names}


def width_profiles(pts: dict, zone: str, band_mm: float) -> dict[str, np.ndarray]:
    """Per band of ``band_mm`` across the width: y centre, the largest and the mean p_nom and
    the mean mu of the points in contact in ``zone`` (NaN where none)."""
    sel = pts["contact"] & (pts["zone"] == zone)
    edges = np.arange(0.0, pts["y"].max() + band_mm, band_mm)
    idx = np.clip(np.digitize(pts["y"], edges) - 1, 0, len(edges) - 2)
    out = {"y_mm": 0.5 * (edges[:-1] + edges[1:])}
    for key in ("p_max", "p_mean", "mu_mean"):
        out[key] = np.full(len(edges) - 1, np.nan)
    for b in range(len(edges) - 1):
        m = sel & (idx == b)
        if m.any():
            out["p_max"][b] = pts["p_nom"][m].max()
            out["p_mean"][b] = pts["p_nom"][m].mean()
            out["mu_mean"][b] = pts["mu"][m].mean()
    return out


def band_width_mm(scenario: dict) -> float:
    """The spacing of the contact points across the width [mm]: the element width over the
    contact points across it (the card's [shell])."""
    shell = scenario.get("shell") or {}
    width = shell.get("element_width_mm") or scenario["sheet"]["element_length_mm"]
    return width / (shell.get("contact_points_v") or 2)


def draw(pts: dict, profiles: dict, x_range: tuple[float, float], title: str, path: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(12.0, 8.0))
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2)
    region = (pts["x"] > x_range[0]) & (pts["x"] < x_range[1])
    c = pts["contact"] & region
    for ax, key, label in ((axes[0, 0], "mu", "mu [-]"), (axes[0, 1], "p_nom", "p_nom [MPa]")):
        ax.scatter(pts["x"][region & ~c], pts["y"][region & ~c], s=4, c="0.8", marker="s",
                   label="no contact")
        sc = ax.scatter(pts["x"][c], pts["y"][c], s=6, c=pts[key][c], marker="s", cmap="viridis")
        fig.colorbar(sc, ax=ax, label=label)
        ax.set_xlabel("x along the strip [mm]")
        ax.set_ylabel("y across the width [mm] (free edge at the top)")
        ax.set_title(f"die side: {label}")
        ax.set_aspect("equal")
        ax.legend(loc="lower right", fontsize=7)
    ax_p, ax_mu = axes[1, 0], axes[1, 1]
    for zone, style in (("die_shoulder", "-o"), ("die_flat", "--s")):
        pr = profiles[zone]
        if zone == "die_shoulder":
            ax_p.plot(pr["y_mm"], pr["p_max"], style, ms=3, label="A2 die shoulder: largest p_nom")
        ax_p.plot(pr["y_mm"], pr["p_mean"], style, ms=3, alpha=0.6, label=f"{zone}: mean p_nom")
        ax_mu.plot(pr["y_mm"], pr["mu_mean"], style, ms=3, label=f"{zone}: mean mu")
    for ax, label in ((ax_p, "p_nom [MPa]"), (ax_mu, "mu [-]")):
        ax.set_xlabel("y across the width [mm] (0: symmetry plane, right end: free edge, A3)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--stroke", type=float, default=55.0, help="punch travel [mm]")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    run_dir = args.run_dir
    out = args.out or run_dir
    out.mkdir(parents=True, exist_ok=True)
    summary = json.loads((run_dir / "summary.json").read_text())
    path, stroke = frame_at(run_dir, args.stroke)
    pts = die_side(path, summary["zone_names"])
    geo = summary["scenario"]["geometry"]
    t = summary["scenario"]["sheet"]["thickness_mm"]
    clearance = geo.get("clearance_mm") or 1.1 * t
    x_open = 0.5 * geo["punch_width_mm"] + clearance
    band = band_width_mm(summary["scenario"])
    profiles = {z: width_profiles(pts, z, band) for z in ("die_shoulder", "die_flat")}
    tag = f"{args.stroke:g}mm"
    title = (f"top-hat 3D, die side of the blank at {stroke:.1f} mm punch travel "
             f"({summary.get('friction_model')}, {summary['scenario']['process']['blankholder_force_kN']:g} kN; "
             "cf. Hol 2013 Figure 5.3)")
    x_range = (x_open - 1.0, x_open + geo["die_radius_mm"] + 16.0)   # shoulder and die flat
    draw(pts, profiles, x_range, title, out / f"die_side_{tag}.png")
    rows = ["zone,y_mm,p_nom_max_MPa,p_nom_mean_MPa,mu_mean"]
    for zone, pr in profiles.items():
        for i in range(len(pr["y_mm"])):
            rows.append(f"{zone},{pr['y_mm'][i]:.4f},{pr['p_max'][i]:.6g},{pr['p_mean'][i]:.6g},"
                        f"{pr['mu_mean'][i]:.6g}")
    (out / f"die_side_{tag}.csv").write_text("\n".join(rows) + "\n")
    sh = profiles["die_shoulder"]
    ok = np.isfinite(sh["p_max"])
    if ok.any():
        y, p = sh["y_mm"][ok], sh["p_max"][ok]
        inner = p[y < 0.5 * y.max()].mean()
        print(f"frame {path.name} at {stroke:.2f} mm: die shoulder largest p_nom {inner:.1f} MPa in "
              f"the inner half of the width, {p[-1]:.1f} MPa at the edge band (y = {y[-1]:.2f} "
              f"mm): edge / inner = {p[-1] / inner:.3f}; mean mu shoulder "
              f"{np.nanmean(sh['mu_mean']):.4f}, flat {np.nanmean(profiles['die_flat']['mu_mean']):.4f}")
    print(f"wrote {out / f'die_side_{tag}.png'} and {out / f'die_side_{tag}.csv'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

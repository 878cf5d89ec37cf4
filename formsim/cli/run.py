"""``formsim run SCENARIO --out DIR [--friction MODEL] [--compare MODEL] [--threads N] [--set key=value]... [--resume | --force]``.

``--threads N`` is ``--set numerics.threads=N``: the threads of the solver's parallel stages
(0, the default, all cores numba may use); the results are the same for every N.

With ``--compare MODEL`` the same scenario is run a second time with ``[friction] model = MODEL``
into ``DIR/MODEL/`` (e.g. the Coulomb baseline), and ``DIR/comparison.png`` (punch force
curves overlaid) and ``DIR/comparison.csv`` (steady and maximum force, zone friction) are
written; DIR's reports are then written again to list and show them.

Run folders: a folder that holds a run (its ``summary.json``, ``history.csv``, ``checkpoint.npz``
or ``sheet.pvd``) is not overwritten: the command is refused (exit status
:data:`EXIT_FOLDER_HOLDS_RUN`) with the way to continue (``--resume``) or replace it
(``--force``). With ``--force`` the files of the previous run (:data:`formsim.output.views.RUN_FILES`,
the VTK frames, a ``--compare`` run's folder) are removed once the card has been read, so no
result of the previous run stays beside the new one; other files in the folder are kept.

Exit status: 0 complete (or stopped at ``--max-steps``) and plausible, 1 NaN/inf in the solution
(last good state written), 2 bad input (one line on stderr; also a card that breaks a mesh or
geometry rule), 3 stopped by the problem's check (the strip left a tool; results up to there
written, the reason in the report and ``stop_reason``), 4 implausible (a plausibility limit
left, e.g. contact pressures above the sheet's hardness: ``violations``; also when the run was
then stopped), 73 the output folder holds a run (no ``--resume`` or ``--force``), 74 an I/O
error (e.g. a read-only ``--out``; one line), 130 interrupted by SIGINT/SIGTERM (a checkpoint is
written; continue with ``--resume``). With ``--compare`` the first of 130, 1, 4, 3, 0 of the
two runs (:func:`formsim.runner.exit_status`).
"""
from __future__ import annotations

import re
import shlex
import sys
import tempfile
from pathlib import Path

from formsim.cli import EXIT_IO_ERROR, add_set_option
from formsim.config.scenario import FRICTION_MODELS

#: exit status when the output folder holds a run and neither --resume nor --force is given
#: (sysexits.h EX_CANTCREAT: the output cannot be created)
EXIT_FOLDER_HOLDS_RUN = 73
#: files whose presence makes a folder hold a run
RUN_MARKERS = ("summary.json", "history.csv", "checkpoint.npz", "sheet.pvd")
_FRAME = re.compile(r"(sheet|tools|contact)_\d{4,}\.vtu")


def add_parser(sub) -> None:
    from formsim.cli import example_epilog

    p = sub.add_parser(
        "run", help="run a forming scenario (top-hat strip drawing)",
        description="Run a forming scenario card into an output folder: history.csv, summary.json, "
        "ParaView frames (sheet.pvd, tools.pvd), figures, report.txt and report.html. With --compare "
        "the same scenario runs again with another friction model into DIR/MODEL, and comparison.png "
        "and comparison.csv are written. A folder that holds a run is not overwritten: continue it "
        "with --resume or replace it with --force. Exit status 0 done and plausible, 1 NaN/inf, 2 bad "
        "input (also a mesh or geometry rule of the card broken), 3 stopped (the strip left a "
        "tool: the run ends there with its reason), 4 implausible (a plausibility limit left, e.g. "
        "contact pressures above the sheet's hardness, a likely unit mix-up; also if then "
        "stopped), 73 DIR holds a run, "
        "74 I/O error (e.g. a read-only DIR), 130 interrupted (continue with --resume).",
        epilog=example_epilog(
            "formsim run scenarios/tophat.toml --out runs/tophat --friction mixed --compare coulomb",
            "formsim run scenarios/tophat.toml --out runs/bhf25 --set process.blankholder_force_kN=25",
            "formsim run scenarios/tophat.toml --out runs/tophat --friction mixed --compare coulomb --resume",
            "formsim run scenarios/tophat.toml --out runs/bhf25 --set process.blankholder_force_kN=25 --force"))
    p.add_argument("scenario", metavar="SCENARIO", help="scenario card (kind = \"scenario\")")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--friction", choices=FRICTION_MODELS, help="override [friction] model")
    p.add_argument("--compare", choices=FRICTION_MODELS, default=None, metavar="MODEL",
                   help="also run with this friction model into DIR/MODEL and write comparison.png/.csv")
    p.add_argument("--resume", action="store_true",
                   help="continue from DIR/checkpoint.npz with the options the run was started with")
    p.add_argument("--force", action="store_true",
                   help="replace the run DIR holds: its files are removed before the new run starts")
    p.add_argument("--max-steps", type=int, default=None, metavar="N",
                   help="stop after N explicit steps (smoke runs)")
    p.add_argument("--springback", action="store_true",
                   help="after the stroke, remove the tools and bring the strip to static "
                        "equilibrium (springback.csv, springback.png, summary springback)")
    p.add_argument("--threads", type=int, default=None, metavar="N",
                   help="threads of the solver (the card's [numerics] threads; default 1, 0 = all "
                        "cores); the results do not depend on it")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--quiet", action="store_true", help="no run report on stdout (report.txt is written)")
    add_set_option(p)
    p.set_defaults(func=main)


def previous_run(folder: Path) -> str | None:
    """What ``folder`` holds: the status in its summary.json ("complete", "interrupted", ...),
    "unfinished" (run files but no readable summary), or None (no run)."""
    from formsim.output import read_summary

    summary = read_summary(folder / "summary.json")
    if summary is not None:
        return str(summary.get("status", "unfinished"))
    return "unfinished" if any((folder / n).exists() for n in RUN_MARKERS) else None


def _refusal(folder: Path, state: str, scenario: str, out: str) -> str:
    resume = f"formsim run {shlex.quote(scenario)} --out {shlex.quote(out)} --resume"
    if state == "interrupted":
        how = f"an interrupted run; continue it with: {resume}, or replace it with --force"
    elif state == "unfinished":
        how = (f"the files of an unfinished run (no summary.json); continue it with: {resume} (if it "
               "wrote a checkpoint), or replace it with --force")
    else:
        how = (f"a finished run (status {state}); replace it with --force, or choose another --out "
               f"(formsim report {shlex.quote(str(folder))} re-prints its report)")
    return f"formsim: error: --out: {folder} holds {how}"


def remove_previous_run(folder: Path) -> list[Path]:
    """Remove the files a formsim run wrote into ``folder`` (:data:`formsim.output.views.RUN_FILES`,
    the numbered VTK frames, and ``MODEL/`` folders of ``--compare`` runs that hold a run);
    other files stay. Returns what was removed."""
    from formsim.output.views import RUN_FILES

    removed = []
    for path in sorted(folder.iterdir()) if folder.is_dir() else []:
        if path.is_file() and (path.name in RUN_FILES or _FRAME.fullmatch(path.name)):
            path.unlink()
            removed.append(path)
        elif path.is_dir() and path.name in FRICTION_MODELS and previous_run(path) is not None:
            removed += remove_previous_run(path)
            if not any(path.iterdir()):
                path.rmdir()
    return removed


def _writable(folder: Path) -> str | None:
    """None if a file can be created in ``folder`` (created if missing), else the reason."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".formsim-probe-"):
            pass   # created the way the atomic writers create their files
    except OSError as exc:
        return exc.strerror or str(exc)
    return None


def main(args) -> int:
    from formsim import compare
    from formsim.config import load_card
    from formsim.config.core import output_path
    from formsim.config.scenario import ScenarioCard
    from formsim.output import views
    from formsim.runner import REPORT, checkpoint_options, exit_status

    if args.max_steps is not None and args.max_steps < 1:
        print("formsim: error: --max-steps: must be a positive integer", file=sys.stderr)
        return 2
    if args.resume and args.force:
        print("formsim: error: --force: --resume continues the run in --out, --force replaces it; "
              "give one", file=sys.stderr)
        return 2
    out = output_path(args.out, "--out", folder=True)
    progress = not args.no_progress
    if args.resume and args.friction is None and args.compare is None and not args.overrides:
        stored = checkpoint_options(out)
        if stored:  # the options the interrupted run was started with
            args.friction = stored.get("friction")
            args.compare = stored.get("compare")
            args.overrides = list(stored.get("overrides") or [])
            if args.max_steps is None:
                args.max_steps = stored.get("max_steps")
    if args.springback:
        args.overrides = [*args.overrides, "springback.enabled=true"]
    if args.threads is not None:
        args.overrides = [*args.overrides, f"numerics.threads={args.threads}"]
    card = load_card(args.scenario, ScenarioCard,
                     [*args.overrides, *([("friction.model", args.friction)] if args.friction else [])])
    model = card.friction.model
    if args.compare == model:
        print(f"formsim: error: --compare {args.compare}: the run already uses that model", file=sys.stderr)
        return 2
    folders = [out] + ([out / args.compare] if args.compare else [])
    if not args.resume:
        for folder in folders:
            state = previous_run(folder)
            if state is not None and not args.force:
                print(_refusal(folder, state, args.scenario, args.out), file=sys.stderr)
                return EXIT_FOLDER_HOLDS_RUN
    for folder in folders:
        reason = _writable(folder)
        if reason:
            print(f"formsim: error: --out: cannot write into {folder} ({reason})", file=sys.stderr)
            return EXIT_IO_ERROR
    if args.force:
        remove_previous_run(out)
    options = {"friction": args.friction, "compare": args.compare,
               "overrides": list(args.overrides), "max_steps": args.max_steps}
    if args.compare:
        runs = compare.compare(args.scenario, out, (model, args.compare), args.overrides, progress,
                               folders={model: out, args.compare: out / args.compare},
                               resume=args.resume, max_steps=args.max_steps, options=options)
        summaries = list(runs.values())
        status = summaries[-1]["status"]
        finished = len(runs) == 2 and status in compare.FINISHED
        if finished:
            views.write_reports(out)  # list and show the comparison files too
        lines = compare.comparison_lines(runs) if finished else []
    else:
        summaries = [compare.run_model(args.scenario, out, args.friction, args.overrides, progress,
                                       resume=args.resume, max_steps=args.max_steps,
                                       options=options)]
        status = summaries[0]["status"]
        lines = []
    if not args.quiet:
        for folder in folders:
            if (folder / REPORT).exists():
                print((folder / REPORT).read_text(encoding="utf-8"))
        for line in lines:
            print(line)
    if status == "nonfinite":
        print("formsim: error: NaN/inf in the solution; run stopped, last good state written to "
              f"{args.out}", file=sys.stderr)
    elif status == "interrupted":
        print(f"formsim: interrupted; continue with: formsim run {shlex.quote(args.scenario)} "
              f"--out {shlex.quote(args.out)} --resume", file=sys.stderr)
    return exit_status(*summaries)

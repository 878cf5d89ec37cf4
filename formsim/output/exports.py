"""Friction tables for the FE codes forming engineers already run: LS-DYNA, Abaqus, OpenRadioss, CSV.

One file holds one or more friction tables on one grid: ``pressure_MPa`` (np,) contact
pressures, strictly increasing; ``speed_mm_s`` (nv,) sliding speeds, strictly increasing; and
per table an :class:`ExportTable`: its ID, ``mu`` (np, nv) friction coefficients [-] and the
conditions it holds for (e.g. ``{"strain [-]": 0.1}``). ``meta`` (the conditions of the whole
file: lubricant, card names, ...) is written as comment lines. The IDs (and the Abaqus names
made from them) are distinct within a file and, with :func:`table_ids` and another first ID,
across files, so several tables drop into one deck. Values are written in the project's
consistent unit system (mm, s, t, N, MPa), which is also consistent for LS-DYNA, Abaqus and
OpenRadioss: use the file in a model built in mm / s / t. Numbers are rounded to what they
mean: mu to :data:`MU_DIGITS` significant digits (the model is not known better), pressures and
speeds to :data:`GRID_DIGITS`, fitted coefficients to :data:`FIT_DIGITS` (the fit errors in the
file are those of the written coefficients). All files are written atomically. The entry points
are :func:`export_tables` and, for one table, :func:`export_table`.

Formats (checked against the keyword manuals):

- ``lsdyna``: per table a ``*DEFINE_TABLE`` (TBID, SFA, OFFA in 10-character fields, then one
  pressure per line in a 20-character field) followed immediately by one ``*DEFINE_CURVE`` per
  pressure, in the same order, with the IDs TBID + 1 ... TBID + np (card 1: LCID, SIDR, SFA,
  SFO, OFFA, OFFO, DATTYP, LCINT in 10-character fields; points: sliding speed and mu in two
  20-character fields). Referenced by ``*CONTACT_(FORMING_)(ONE_WAY_)SURFACE_TO_SURFACE`` with
  FS = 2 and FD = TBID: "the dynamic coefficient of friction points to the table, giving the
  coefficient of friction as a function of the relative velocity and pressure" (LS-DYNA keyword
  manual, *CONTACT card 2).
- ``abaqus``: per table ``*SURFACE INTERACTION, NAME=FORMSIM_FRICTION_<ID>`` + ``*FRICTION``
  with tabular data lines ``friction coefficient, slip rate, contact pressure`` (Abaqus keywords
  reference, *FRICTION: isotropic data line fields 1 mu, 2 slip rate, 3 contact pressure, 4
  temperature, 5.. field variables); the slip rate varies fastest, then the pressure, as Abaqus
  requires for tabular dependencies. No DEPENDENCIES parameter: it counts field variables only,
  and slip rate and pressure are built-in columns. The ``*CONTACT PAIR, INTERACTION=`` lines
  that use it are given as comments.
- ``radioss``: per table ``/FRICTION/<ID>`` with Ifric = 2, the Darmstadt law
  ``mu = Fric + C1 e^(C2 v) p^2 + C3 e^(C4 v) p + C5 e^(C6 v)`` (OpenRadioss engine i7for3.F,
  MFROT = 2), fitted to the table by least squares (:func:`fit_darmstadt`); card lines
  ``Ifric Ifiltr Xfreq Iform`` (%10d%10d%20g%10d), ``C1..C5`` (5 x 20), ``C6 Fric VISf``
  (3 x 20). The pressure and speed range of the fit and its errors are written into the file
  (the law is a quadratic in p: outside that range it extrapolates) and returned.
- ``csv``: long format ``table_id, <conditions>, pressure [MPa], sliding_speed [mm/s], mu [-]``
  after ``#`` comment lines.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
from scipy.optimize import least_squares

from formsim.output.atomic import atomic_write_text
from formsim.output.tables import csv_text as _table_csv_text

FORMATS = ("csv", "lsdyna", "abaqus", "radioss")
#: file suffixes each format is written with (the first is the usual one)
SUFFIXES = {"csv": (".csv",), "lsdyna": (".k", ".key", ".dyn"), "abaqus": (".inp",),
            "radioss": (".rad", ".inc")}
#: first table ID of a file unless another is given
DEFAULT_TABLE_ID = 1000
#: largest ID that fits an LS-DYNA 10-character field with a leading blank
MAX_ID = 999_999_999
#: significant digits written: mu, grid values (pressure, speed), fitted coefficients
MU_DIGITS = 4
GRID_DIGITS = 6
FIT_DIGITS = 7
#: Abaqus interaction names are ABAQUS_NAME_<table ID>
ABAQUS_NAME = "FORMSIM_FRICTION"
#: maximum line length of an LS-DYNA keyword file in fixed format
LSDYNA_LINE = 80
UNITS_NOTE = "units: mm, s, t, N, MPa (pressure in MPa, sliding speed in mm/s, mu [-])"


@dataclass(frozen=True, eq=False)
class ExportTable:
    """One friction table of an export file: ``mu`` (np, nv) [-] on the file's pressure x speed
    grid, its ``table_id`` and the ``conditions`` it holds for (name with unit -> value, e.g.
    ``{"strain [-]": 0.1}``)."""

    table_id: int
    mu: np.ndarray
    conditions: Mapping[str, Any] = field(default_factory=dict)

    def label(self) -> str:
        """``"strain [-] = 0.1"`` (the conditions as text; ``"table <ID>"`` without any)."""
        return ", ".join(f"{k} = {v}" for k, v in self.conditions.items()) or f"table {self.table_id}"


def id_stride(n_pressure: int) -> int:
    """Distance between the IDs of consecutive tables of a file: the smallest power of ten above
    ``n_pressure``, so that an LS-DYNA table's curves (ID + 1 ... ID + n_pressure) never reach
    the next table's ID (48 pressures: 1000, 1100, 1200, ...)."""
    return 10 ** len(str(int(n_pressure)))


def table_ids(n_tables: int, n_pressure: int, first: int = DEFAULT_TABLE_ID) -> list[int]:
    """IDs of ``n_tables`` tables of ``n_pressure`` pressures from ``first`` on (:func:`id_stride`)."""
    return [first + k * id_stride(n_pressure) for k in range(n_tables)]


def _check_axes(pressure_MPa, speed_mm_s) -> tuple[np.ndarray, np.ndarray]:
    p = np.asarray(pressure_MPa, dtype=np.float64)
    v = np.asarray(speed_mm_s, dtype=np.float64)
    for name, a in (("pressure_MPa", p), ("speed_mm_s", v)):
        if a.ndim != 1 or a.size < 1:
            raise ValueError(f"{name} must be a non-empty 1D array, got shape {a.shape}")
        if not np.all(np.isfinite(a)) or np.any(a < 0.0):
            raise ValueError(f"{name} must be finite and >= 0")
        if np.any(np.diff(a) <= 0.0):
            raise ValueError(f"{name} must be strictly increasing")
    return p, v


def _check_grid(pressure_MPa, speed_mm_s, mu) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    p, v = _check_axes(pressure_MPa, speed_mm_s)
    m = np.asarray(mu, dtype=np.float64)
    if m.shape != (p.size, v.size):
        raise ValueError(f"mu must have shape (n_pressure, n_speed) = {(p.size, v.size)}, got {m.shape}")
    if not np.all(np.isfinite(m)) or np.any(m < 0.0):
        raise ValueError("mu must be finite and >= 0")
    return p, v, m


def _check_tables(p: np.ndarray, v: np.ndarray, tables: Sequence[ExportTable]) -> list[ExportTable]:
    """The tables with checked mu arrays; IDs positive, at most MAX_ID and, with their curve
    IDs (ID ... ID + n_pressure), distinct."""
    if not tables:
        raise ValueError("an export needs at least one table")
    out, used = [], []
    for t in tables:
        tid = int(t.table_id)
        if tid < 1 or tid + p.size > MAX_ID:
            raise ValueError(f"table ID {tid}: IDs must lie in [1, {MAX_ID - p.size}]")
        span = (tid, tid + p.size)
        for a, b in used:
            if span[0] <= b and a <= span[1]:
                raise ValueError(f"table ID {tid}: its IDs {span[0]}-{span[1]} overlap those of "
                                 f"table {a} ({a}-{b})")
        used.append(span)
        out.append(ExportTable(tid, _check_grid(p, v, t.mu)[2], dict(t.conditions)))
    return out


def _meta_lines(meta: Mapping[str, Any], prefix: str, width: int | None = None) -> list[str]:
    """``prefix key = value`` lines (one line each, cut to ``width`` characters if given)."""
    lines = []
    for key, value in meta.items():
        text = f"{prefix} {key} = {value}".replace("\n", " ").replace("\r", " ")
        lines.append(text[:width] if width else text)
    return lines


def _num(value, digits: int | None = None) -> str:
    """``value`` with ``digits`` significant digits (always with a decimal point or exponent, as
    a real number); None: the shortest text that reads back to the same float64."""
    if digits is None:
        return repr(float(value))
    text = f"{float(value):.{digits}g}"
    return text + ".0" if text.lstrip("-").isdigit() else text


def fixed_real(value: float, width: int, digits: int | None = None) -> str:
    """``value`` right-aligned in a ``width``-character field, with ``digits`` significant
    digits (None: every digit that fits).

    At least one leading blank is kept so that neighbouring fields never touch. Uses the text
    of :func:`_num` when it fits, otherwise fewer significant digits. Raises ValueError if not
    even one digit fits.
    """
    value = float(value)
    text = _num(value, digits)
    if len(text) < width:
        return text.rjust(width)
    for d in range(min(digits or 17, 17), 0, -1):
        text = _num(value, d)
        if len(text) < width and np.isfinite(float(text)):
            return text.rjust(width)
    raise ValueError(f"{value} does not fit in {width} characters")


def fixed_int(value: int, width: int = 10) -> str:
    """``value`` right-aligned in a ``width``-character field (at least one leading blank)."""
    text = str(int(value))
    if len(text) >= width:
        raise ValueError(f"{value} does not fit in {width} characters")
    return text.rjust(width)


# ---------------------------------------------------------------------------- LS-DYNA
def lsdyna_text(pressure_MPa, speed_mm_s, tables: Sequence[ExportTable],
                meta: Mapping[str, Any] | None = None) -> str:
    """LS-DYNA keyword text: per table a *DEFINE_TABLE of pressures and one *DEFINE_CURVE (mu
    against sliding speed) per pressure, curve IDs ``table_id + 1 .. table_id + n_pressure``.
    See the module docstring."""
    p, v = _check_axes(pressure_MPa, speed_mm_s)
    tables = _check_tables(p, v, tables)
    if v.size < 2:
        raise ValueError("LS-DYNA curves need at least two sliding speeds (a *DEFINE_CURVE has >= 2 points)")
    w = LSDYNA_LINE
    lines = ["*KEYWORD",
             "$ friction tables written by formsim (Hol 2013 multi-scale friction model)",
             f"$ {UNITS_NOTE}"[:w],
             "$ use with *CONTACT_..._SURFACE_TO_SURFACE: FS = 2.0, FD = the table ID below"[:w],
             "$ (FS = 2 needs the contact thickness offset option, LS-DYNA manual *CONTACT)",
             *_meta_lines(meta or {}, "$", w)]
    for t in tables:
        lines += [f"$ table {t.table_id} (curves {t.table_id + 1}-{t.table_id + p.size}): {t.label()}"[:w],
                  "*DEFINE_TABLE",
                  "$#    tbid       sfa      offa",
                  fixed_int(t.table_id) + fixed_real(1.0, 10) + fixed_real(0.0, 10),
                  "$#    pressure [MPa]"]
        lines += [fixed_real(pi, 20, GRID_DIGITS) for pi in p]
        for i, pi in enumerate(p):
            lines += ["*DEFINE_CURVE",
                      f"$ mu against sliding speed [mm/s] at contact pressure {_num(pi, GRID_DIGITS)} MPa"[:w],
                      "$#    lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint",
                      fixed_int(t.table_id + 1 + i) + fixed_int(0) + fixed_real(1.0, 10)
                      + fixed_real(1.0, 10) + fixed_real(0.0, 10) + fixed_real(0.0, 10)
                      + fixed_int(0) + fixed_int(0),
                      "$#       speed [mm/s]              mu [-]"]
            lines += [fixed_real(vj, 20, GRID_DIGITS) + fixed_real(t.mu[i, j], 20, MU_DIGITS)
                      for j, vj in enumerate(v)]
    lines.append("*END")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------- Abaqus
def abaqus_name(table_id: int, name: str = ABAQUS_NAME) -> str:
    """The Abaqus interaction name of a table: ``FORMSIM_FRICTION_<ID>``."""
    return f"{name}_{int(table_id)}"


def abaqus_text(pressure_MPa, speed_mm_s, tables: Sequence[ExportTable],
                meta: Mapping[str, Any] | None = None, *, name: str = ABAQUS_NAME) -> str:
    """Abaqus input fragment: per table *SURFACE INTERACTION (NAME = :func:`abaqus_name`) and
    *FRICTION tabular (mu, slip rate, pressure), with the *CONTACT PAIR lines as comments."""
    p, v = _check_axes(pressure_MPa, speed_mm_s)
    tables = _check_tables(p, v, tables)
    lines = ["** friction tables written by formsim (Hol 2013 multi-scale friction model)",
             f"** {UNITS_NOTE}",
             "** data lines: friction coefficient, slip rate [mm/s], contact pressure [MPa]",
             *_meta_lines(meta or {}, "**")]
    for t in tables:
        label = abaqus_name(t.table_id, name)
        lines += [f"** interaction {label}: {t.label()}",
                  "** use it in the model with (surface names of your model):",
                  f"** *CONTACT PAIR, INTERACTION={label}",
                  "** SHEET_SURFACE, TOOL_SURFACE",
                  f"*SURFACE INTERACTION, NAME={label}",
                  "*FRICTION"]
        for i, pi in enumerate(p):
            for j, vj in enumerate(v):
                lines.append(f"{_num(t.mu[i, j], MU_DIGITS)}, {_num(vj, GRID_DIGITS)}, {_num(pi, GRID_DIGITS)}")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------- OpenRadioss
@dataclass(frozen=True)
class DarmstadtFit:
    """Darmstadt law parameters (OpenRadioss /FRICTION Ifric = 2) in mm, s, MPa.

    mu = Fric + C1 e^(C2 v) p^2 + C3 e^(C4 v) p + C5 e^(C6 v), p [MPa], v [mm/s];
    C1 [1/MPa^2], C3 [1/MPa], C5 [-], C2, C4, C6 [s/mm]. rms_error / max_abs_error: fit
    residuals of mu over the table [-]; pressure_range_MPa / speed_range_mm_s: the grid it was
    fitted on (outside it the law extrapolates).
    """

    fric: float
    c: tuple[float, float, float, float, float, float]
    rms_error: float
    max_abs_error: float
    pressure_range_MPa: tuple[float, float] = (0.0, 0.0)
    speed_range_mm_s: tuple[float, float] = (0.0, 0.0)

    def mu(self, pressure_MPa, speed_mm_s) -> np.ndarray:
        """The fitted law at broadcast (pressure [MPa], speed [mm/s])."""
        return darmstadt(pressure_MPa, speed_mm_s, self.fric, self.c)


def darmstadt(pressure_MPa, speed_mm_s, fric: float, c) -> np.ndarray:
    """Darmstadt friction law, OpenRadioss /FRICTION Ifric = 2 (engine i7for3.F, MFROT = 2)."""
    p = np.asarray(pressure_MPa, dtype=np.float64)
    v = np.asarray(speed_mm_s, dtype=np.float64)
    c1, c2, c3, c4, c5, c6 = c
    return fric + c1 * np.exp(c2 * v) * p * p + c3 * np.exp(c4 * v) * p + c5 * np.exp(c6 * v)


#: bound on the scaled exponents C2 v_ref, C4 v_ref, C6 v_ref (keeps exp() finite in the fit)
_EXP_BOUND = 50.0


def fit_darmstadt(pressure_MPa, speed_mm_s, mu, digits: int | None = None) -> DarmstadtFit:
    """Least-squares fit of the Darmstadt law to a table mu (np, nv) [-].

    Fitted in scaled variables p / p_ref and v / v_ref (the largest grid values) so that all
    seven parameters are of order one; a few starts for the speed decay C6 are tried, each
    started from the linear least-squares solution for (Fric, C1, C3, C5) with C2 = C4 = 0, and
    the best is kept (scipy.optimize.least_squares, trust-region reflective, exponents bounded
    by +-50 / v_ref). digits: round the parameters to that many significant digits (as they are
    written); the errors are those of the rounded parameters.
    """
    p, v, m = _check_grid(pressure_MPa, speed_mm_s, mu)
    p_ref = p[-1] if p[-1] > 0 else 1.0
    v_ref = v[-1] if v[-1] > 0 else 1.0
    P, V = np.meshgrid(p / p_ref, v / v_ref, indexing="ij")
    P, V, M = P.ravel(), V.ravel(), m.ravel()

    def residual(x):
        return darmstadt(P, V, x[0], x[1:]) - M

    lo = np.array([-np.inf, -np.inf, -_EXP_BOUND, -np.inf, -_EXP_BOUND, -np.inf, -_EXP_BOUND])
    hi = -lo
    best = None
    for c6 in (-0.5, -2.0, -8.0, -32.0):
        basis = np.column_stack([np.ones_like(P), P * P, P, np.exp(c6 * V)])
        lin = np.linalg.lstsq(basis, M, rcond=None)[0]
        x0 = np.array([lin[0], lin[1], 0.0, lin[2], 0.0, lin[3], c6])
        sol = least_squares(residual, x0, bounds=(lo, hi), method="trf", x_scale="jac",
                            xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=4000)
        if best is None or sol.cost < best.cost:
            best = sol
    x = best.x
    fric = float(x[0])
    c = (x[1] / p_ref**2, x[2] / v_ref, x[3] / p_ref, x[4] / v_ref, x[5], x[6] / v_ref)
    if digits is not None:
        fric = float(_num(fric, digits))
        c = tuple(float(_num(ci, digits)) for ci in c)
    r = darmstadt(p[:, None], v[None, :], fric, c) - m
    return DarmstadtFit(fric=fric, c=tuple(float(ci) for ci in c),
                        rms_error=float(np.sqrt(np.mean(r * r))), max_abs_error=float(np.max(np.abs(r))),
                        pressure_range_MPa=(float(p[0]), float(p[-1])),
                        speed_range_mm_s=(float(v[0]), float(v[-1])))


def radioss_text(fits: Sequence[tuple[ExportTable, DarmstadtFit]], meta: Mapping[str, Any] | None = None, *,
                 title: str = "formsim Darmstadt fit") -> str:
    """OpenRadioss starter fragment: per (table, fit) a /FRICTION/<table ID> with Ifric = 2 and
    the fitted coefficients, the fitted range and the fit errors as comments."""
    lines = ["# friction laws written by formsim (Hol 2013 multi-scale friction model)",
             f"# {UNITS_NOTE}",
             "# Darmstadt law (Ifric = 2): mu = Fric + C1 e^(C2 v) p^2 + C3 e^(C4 v) p + C5 e^(C6 v)",
             "# reference from /INTER (TYPE7, 24, 25): Fric_ID = the /FRICTION ID below",
             *_meta_lines(meta or {}, "#")]
    for t, fit in fits:
        c1, c2, c3, c4, c5, c6 = fit.c
        (p0, p1), (v0, v1) = fit.pressure_range_MPa, fit.speed_range_mm_s
        lines += [f"# /FRICTION/{t.table_id}: {t.label()}",
                  f"# fitted on p = {_num(p0, GRID_DIGITS)}-{_num(p1, GRID_DIGITS)} MPa, "
                  f"v = {_num(v0, GRID_DIGITS)}-{_num(v1, GRID_DIGITS)} mm/s (extrapolated outside)",
                  f"# least-squares fit to the table: rms error {fit.rms_error:.3e}, "
                  f"max abs error {fit.max_abs_error:.3e} (mu [-])",
                  f"/FRICTION/{t.table_id}",
                  f"{title} {t.label()}"[:100],
                  "#   I_fric   I_filtr              X_freq    I_form",
                  fixed_int(2) + fixed_int(0) + fixed_real(0.0, 20) + fixed_int(1),
                  "#                 C1                  C2                  C3                  C4                  C5",
                  "".join(fixed_real(x, 20, FIT_DIGITS) for x in (c1, c2, c3, c4, c5)),
                  "#                 C6                FRIC               VIS_f",
                  "".join(fixed_real(x, 20, FIT_DIGITS) for x in (c6, fit.fric, 0.0))]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------- CSV
CSV_COLUMNS = ("pressure [MPa]", "sliding_speed [mm/s]", "mu [-]")


def csv_text(pressure_MPa, speed_mm_s, tables: Sequence[ExportTable],
             meta: Mapping[str, Any] | None = None) -> str:
    """Long-format CSV, one row per (table, pressure, speed): ``table_id``, the tables'
    conditions, then :data:`CSV_COLUMNS`, after ``#`` metadata lines."""
    p, v = _check_axes(pressure_MPa, speed_mm_s)
    tables = _check_tables(p, v, tables)
    conditions = list(dict.fromkeys(k for t in tables for k in t.conditions))
    rows = [{"table_id": t.table_id, **{k: str(t.conditions.get(k, "")) for k in conditions},
             CSV_COLUMNS[0]: _num(pi, GRID_DIGITS), CSV_COLUMNS[1]: _num(vj, GRID_DIGITS),
             CSV_COLUMNS[2]: _num(t.mu[i, j], MU_DIGITS)}
            for t in tables for i, pi in enumerate(p) for j, vj in enumerate(v)]
    comments = ["friction tables written by formsim", *(f"{k} = {x}" for k, x in (meta or {}).items())]
    return _table_csv_text(rows, ["table_id", *conditions, *CSV_COLUMNS], comments)


# ---------------------------------------------------------------------------- entry points
def export_tables(fmt: str, path: str | Path, pressure_MPa, speed_mm_s, tables: Sequence[ExportTable],
                  meta: Mapping[str, Any] | None = None) -> dict:
    """Write the friction tables (pressure [MPa] x sliding speed [mm/s] -> mu [-]) as ``fmt``
    into the one file ``path``.

    fmt: one of :data:`FORMATS`. Returns a report dict: ``format``, ``path``, ``n_pressure``,
    ``n_speed`` and ``tables``, one dict per table with ``table_id``, ``conditions`` and, for
    ``lsdyna``, ``curve_ids`` (first, last); ``abaqus``, ``name``; ``radioss``, the fitted
    ``fric``, ``c`` (C1..C6), ``rms_error``, ``max_abs_error`` [-] and the fitted ranges.
    """
    if fmt not in FORMATS:
        raise ValueError(f"unknown export format {fmt!r}; choose one of {', '.join(FORMATS)}")
    p, v = _check_axes(pressure_MPa, speed_mm_s)
    tables = _check_tables(p, v, tables)
    meta = dict(meta or {})
    rows = [{"table_id": t.table_id, "conditions": dict(t.conditions)} for t in tables]
    if fmt == "lsdyna":
        text = lsdyna_text(p, v, tables, meta)
        for r, t in zip(rows, tables):
            r["curve_ids"] = (t.table_id + 1, t.table_id + p.size)
    elif fmt == "abaqus":
        text = abaqus_text(p, v, tables, meta)
        for r, t in zip(rows, tables):
            r["name"] = abaqus_name(t.table_id)
    elif fmt == "radioss":
        fits = [(t, fit_darmstadt(p, v, t.mu, FIT_DIGITS)) for t in tables]
        text = radioss_text(fits, meta)
        for r, (_, fit) in zip(rows, fits):
            r.update(fric=fit.fric, c=list(fit.c), rms_error=fit.rms_error, max_abs_error=fit.max_abs_error,
                     pressure_range_MPa=fit.pressure_range_MPa, speed_range_mm_s=fit.speed_range_mm_s)
    else:
        text = csv_text(p, v, tables, meta)
    atomic_write_text(path, text)
    return {"format": fmt, "path": str(path), "n_pressure": p.size, "n_speed": v.size, "tables": rows}


def export_table(fmt: str, path: str | Path, pressure_MPa, speed_mm_s, mu,
                 meta: Mapping[str, Any] | None = None, *, table_id: int = DEFAULT_TABLE_ID,
                 conditions: Mapping[str, Any] | None = None) -> dict:
    """One friction table ``mu`` (np, nv) [-] as ``fmt`` (see :func:`export_tables`)."""
    return export_tables(fmt, path, pressure_MPa, speed_mm_s,
                         [ExportTable(table_id, np.asarray(mu), dict(conditions or {}))], meta)

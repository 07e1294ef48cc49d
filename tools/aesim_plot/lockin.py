"""lockin: vortex lock-in from a kind = sweep file over the wind speed (`aesim sweep
SCENARIO --param flow.U=A:B:N [--both-directions]` of a vortex-shedding model:
wake_oscillator, flaga, vortex_harmonic; docs/models.md, "Vortex-induced vibration").

Top: the heave (cross-flow) amplitude x/D against the reduced velocity U/U_vc (U_vc =
f_s D/St, so U/U_vc = f_v/f_s from the rows' shedding_hz and structure_hz). Bottom: the
response frequency over the structure's, f/f_s, with the shedding frequency St U/D (the
diagonal f_v/f_s = U/U_vc) and f = f_s drawn. Up sweeps blue ▲ on a solid line, down
sweeps orange ▽ dashed; filled markers are `lock_in` runs, hollow ones other limit cycles,
grey crosses anything else. The lock-in band of each direction (the range of U/U_vc of its
lock_in runs) is shaded. D is the root attribute chord (geometry.area defaults to it; give
--diameter when the scenario sets another area).
"""
import numpy as np

from .bifurcation import read as read_sweep
from .figure import UsageError
from .schema import InputError

KINDS = ("sweep",)
ROWS = "/sweep/rows"


def add_arguments(p):
    p.add_argument("--diameter", type=float, metavar="D",
                   help="reference dimension D in m (default: the file's chord)")


def plot(f, fig, args):
    d = read_sweep(f)
    n = len(d["value"])
    fv = f.numbers(f"{ROWS}/shedding_hz", shape=(n,))
    fs = f.numbers(f"{ROWS}/structure_hz", shape=(n,))
    if not np.any(np.isfinite(fv) & np.isfinite(fs)):
        raise InputError(f"{f.path}: {ROWS}/shedding_hz is NaN in every row: not a sweep of a "
                         f"vortex-shedding model (aero model {f.root_attr('aero_model', '?')})")
    freq = f.numbers(f"{ROWS}/frequency_hz", shape=(n,))
    D = args.diameter
    if D is None:
        D = f.root_attr("chord", None)
        if D is None:
            raise UsageError(f"{f.path} has no root attribute chord: give --diameter")
    D = float(D)
    if not D > 0:
        raise UsageError(f"--diameter {D:g}: must be positive")
    r = fv / fs
    amp = np.abs(d["amp"]["x"]) / D
    fr = freq / fs
    locked = d["verdict"] == "lock_in"
    lco = d["verdict"] == "limit_cycle"
    ax_a, ax_f = fig.subplots(2, 1, sharex=True)
    styles = {"up": ("^", "-", "tab:blue", "sweep up"),
              "down": ("v", "--", "tab:orange", "sweep down")}
    bands = {}
    for direction in ("up", "down"):
        rows = np.flatnonzero(d["direction"] == direction)
        if len(rows) == 0:
            continue
        marker, ls, colour, name = styles[direction]
        for ax, y in ((ax_a, amp), (ax_f, fr)):
            ax.plot(r[rows], y[rows], ls=ls, color=colour, lw=1.1, alpha=0.8)
            k = rows[locked[rows]]
            ax.plot(r[k], y[k], marker, color=colour, ms=6, lw=0, mfc=colour,
                    label=f"{name}: lock_in" if ax is ax_a else None)
            k = rows[lco[rows]]
            ax.plot(r[k], y[k], marker, color=colour, ms=6, lw=0, mfc="white",
                    label=f"{name}: limit cycle" if ax is ax_a and len(k) else None)
            k = rows[~(locked[rows] | lco[rows])]
            ax.plot(r[k], y[k], "x", color="0.4", ms=5, lw=0,
                    label="other verdict" if ax is ax_a and len(k) and direction == "up" else None)
        k = rows[locked[rows]]
        if len(k):
            bands[direction] = [float(np.min(r[k])), float(np.max(r[k]))]
            for ax in (ax_a, ax_f):
                ax.axvspan(*bands[direction], color=colour, alpha=0.08, lw=0)
    lo, hi = np.nanmin(r), np.nanmax(r)
    ax_f.plot([lo, hi], [lo, hi], color="tab:green", lw=1.3, ls=":", label="St U/D (shedding)")
    ax_f.axhline(1.0, color="tab:red", lw=1.0, ls=":", label="f_s (structure)")
    ax_a.set_ylabel("heave amplitude x/D", fontsize="small")
    ax_a.set_ylim(bottom=0)
    ax_f.set_ylabel("response frequency f/f_s", fontsize="small")
    ax_f.set_xlabel("reduced velocity U/U_vc = St U/(f_s D)")
    for ax in (ax_a, ax_f):
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(loc="upper left", fontsize="x-small", framealpha=0.9)
    what = f"vortex lock-in ({f.root_attr('aero_model', '')}): {n} runs"
    ax_a.set_title(args.title or f.title(what), fontsize="medium")
    peak = int(np.nanargmax(amp)) if np.any(np.isfinite(amp)) else None
    return {"rows": n, "lock_in_runs": int(np.count_nonzero(locked)), "bands": bands,
            "peak_amplitude_D": float(amp[peak]) if peak is not None else None,
            "peak_u_over_uvc": float(r[peak]) if peak is not None else None,
            "diameter": D}

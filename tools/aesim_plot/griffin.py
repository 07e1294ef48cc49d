"""griffin: the Griffin plot — cross-flow amplitude against the Scruton number — from a
kind = sweep file whose runs differ in their damping or mass (e.g. `aesim sweep SCENARIO
--param structure.zeta_x=A:B:N` of a vortex-shedding model at the critical speed;
docs/models.md, "Vortex-induced vibration").

One point per row: the heave amplitude x/D against the row's `scruton_x`
(Sc = 2 m δ_s/(ρ D²), docs/output.md), log–log. Filled markers are `lock_in` runs, hollow
ones other limit cycles, grey crosses anything else. `--en-clat C` draws EN 1991-1-4 Annex E
approach 1 for a section moving as a whole, y/D = c_lat/(4π St² Sc) (K = 1/(4π), K_w = 1),
with `--strouhal` (default 0.2). D is the file's chord (`--diameter` otherwise).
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
    p.add_argument("--en-clat", type=float, metavar="C",
                   help="draw EN 1991-1-4 E approach 1 with this lateral force coefficient")
    p.add_argument("--strouhal", type=float, default=0.2, metavar="St",
                   help="Strouhal number for --en-clat (default 0.2)")


def plot(f, fig, args):
    d = read_sweep(f)
    n = len(d["value"])
    sc = f.numbers(f"{ROWS}/scruton_x", shape=(n,))
    D = args.diameter if args.diameter is not None else f.root_attr("chord", None)
    if D is None:
        raise UsageError(f"{f.path} has no root attribute chord: give --diameter")
    D = float(D)
    if not D > 0:
        raise UsageError(f"--diameter {D:g}: must be positive")
    amp = np.abs(d["amp"]["x"]) / D
    good = np.isfinite(sc) & (sc > 0) & np.isfinite(amp) & (amp > 0)
    if np.count_nonzero(good) < 2:
        raise InputError(f"{f.path}: fewer than two rows with a positive Scruton number and "
                         f"heave amplitude (is heave moving and damped?)")
    locked = d["verdict"] == "lock_in"
    lco = d["verdict"] == "limit_cycle"
    ax = fig.subplots(1, 1)
    for sel, style, label in ((good & locked, dict(marker="o", mfc="tab:blue"), "lock_in"),
                              (good & lco, dict(marker="o", mfc="white"), "limit cycle"),
                              (good & ~(locked | lco), dict(marker="x", mfc="0.4"),
                               "other verdict")):
        if np.any(sel):
            ax.plot(sc[sel], amp[sel], ls="none", ms=8, color="tab:blue" if style["marker"] ==
                    "o" else "0.4", label=label, **style)
    order = np.argsort(sc[good])
    ax.plot(sc[good][order], amp[good][order], color="tab:blue", lw=1.5, alpha=0.8)
    en = None
    if args.en_clat is not None:
        if not (args.en_clat > 0 and args.strouhal > 0):
            raise UsageError("--en-clat and --strouhal must be positive")
        s = np.geomspace(np.min(sc[good]), np.max(sc[good]), 50)
        ax.plot(s, args.en_clat / (4 * np.pi * args.strouhal ** 2 * s), color="tab:red",
                ls=":", lw=1.4, label=f"EN 1991-1-4 E approach 1, c_lat = {args.en_clat:g}, "
                                       f"St = {args.strouhal:g} (K = 1/4π, K_w = 1)")
        en = {"clat": args.en_clat, "strouhal": args.strouhal}
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Scruton number Sc = 2 m δ_s/(ρ D²)")
    ax.set_ylabel("heave amplitude x/D", fontsize="small")
    ax.grid(True, which="both", lw=0.4, alpha=0.5)
    ax.legend(loc="upper right", fontsize="x-small", framealpha=0.9)
    ax.set_title(args.title or f.title(f"Griffin plot: {d['param']} sweep, {n} runs"),
                 fontsize="medium")
    # the log–log slope of amplitude against Sc (−1 for a linear resonance)
    slope = float(np.polyfit(np.log(sc[good]), np.log(amp[good]), 1)[0])
    return {"rows": n, "points": int(np.count_nonzero(good)), "lock_in_runs":
            int(np.count_nonzero(locked)), "scruton": [float(v) for v in sc[good]],
            "amplitude_D": [float(v) for v in amp[good]], "loglog_slope": slope, "en": en}

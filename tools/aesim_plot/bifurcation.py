"""bifurcation: LCO amplitude against the swept parameter, for a kind = sweep file
(`aesim sweep`; docs/output.md, "kind = sweep").

One point per row of /sweep/rows. Up sweeps (direction +1) are blue ▲ on a solid line, down
sweeps (−1) orange ▽ on a dashed line, so a hysteresis loop shows as two branches. Filled
markers are runs whose verdict is `limit_cycle` (or `lock_in`, a vortex model's); other
verdicts are grey crosses at their last measured amplitude (a decayed run sits near zero). A dof whose amplitudes are all zero
(locked) is left out.

The linear flutter speed is drawn when the sweep is over the speed and the file carries it
(root attribute `linear_flutter_speed`) or `--linear FILE` gives an `aesim linear` or
`aesim compare` file of the same scenario.
"""
import numpy as np

from .figure import UsageError
from .rootlocus import read_critical
from .schema import AesimFile, InputError

KINDS = ("sweep",)

ROWS = "/sweep/rows"
VERDICT_CODES = {0: "undetermined", 1: "decaying", 2: "growing", 3: "limit_cycle",
                 4: "divergence", 5: "irregular", 6: "limit_exceeded", 7: "lock_in"}
# Swept keys that are the speed, and the units of the linear file's speed they match.
SPEED_KEYS = {"flow.U": "mps", "typical_section.U_star": "scenario"}


def add_arguments(p):
    p.add_argument("--dof", choices=("both", "x", "theta"), default="both",
                   help="amplitudes to plot (default both; a locked dof is left out)")
    p.add_argument("--semichords", action="store_true",
                   help="heave amplitude as x/b (needs --linear or a chord in the file)")
    p.add_argument("--linear", metavar="FILE.h5",
                   help="take the linear flutter speed from this aesim linear or compare file")


def read(f):
    f.group(ROWS)
    value = f.numbers(f"{ROWS}/value", shape=(None,))
    n = len(value)
    if n == 0:
        raise InputError(f"{f.path}: {ROWS}/value is empty (no runs in the sweep)")
    d = {"value": value,
         "direction": np.where(f.numbers(f"{ROWS}/direction", shape=(n,)) < 0, "down", "up"),
         "amp": {"x": f.numbers(f"{ROWS}/amplitude_x", shape=(n,)),
                 "theta": f.numbers(f"{ROWS}/amplitude_theta", shape=(n,))}}
    if f.is_dataset("/sweep/verdicts"):
        d["verdict"] = np.array(f.strings("/sweep/verdicts", n))
    else:
        codes = f.numbers(f"{ROWS}/verdict", shape=(n,))
        d["verdict"] = np.array([VERDICT_CODES.get(int(c), str(int(c))) if np.isfinite(c)
                                 else "undetermined" for c in codes])
    d["param"] = str(f.root_attr("param"))
    d["param_units"] = str(f.root_attr("param_units", ""))
    d["linear_flutter"] = f.root_attr("linear_flutter_speed", None)
    return d


def linear_flutter_from(path, want):
    """(speed, type) of the lowest flutter-type critical speed (flutter, galloping, torsional
    galloping) of an aesim linear or compare file, `want` = 'mps' or 'scenario' units;
    (None, None) when it has none."""
    with AesimFile(path, "bifurcation --linear", ("linear", "compare")) as g:
        if g.kind == "compare":
            v = g.root_attr("linear_flutter_speed", None)
            kind = str(g.root_attr("linear_flutter_type", "") or "flutter")
            try:
                v = float(v)
                if want == "mps":
                    v *= float(g.root_attr("speed_unit", 1.0))
            except (TypeError, ValueError):
                return None, None
            return (v, kind) if np.isfinite(v) else (None, None)
        crit = read_critical(g, use_mps=(want == "mps"))
        fl = [(u, t) for t, u in zip(crit["type"], crit["speed"])
              if t in ("flutter", "galloping", "torsional_galloping") and np.isfinite(u)]
        return min(fl) if fl else (None, None)


def param_label(d):
    if d["param"] == "flow.U":
        return "wind speed U (m/s)"
    if d["param"] == "typical_section.U_star":
        return "reduced speed U* = U/(b ω_α)"
    units = d["param_units"]
    return f"{d['param']} ({units})" if units and units != "-" else d["param"]


def plot(f, fig, args):
    d = read(f)
    dofs = [k for k in ("x", "theta") if args.dof in ("both", k)]
    if args.dof == "both":
        moving = [k for k in dofs if np.nanmax(np.abs(d["amp"][k]), initial=0) > 0]
        dofs = moving or dofs
    lf, lf_type = d["linear_flutter"], "flutter"
    if args.linear:
        if d["param"] not in SPEED_KEYS:
            raise UsageError(f"--linear: the sweep is over {d['param']}, not the speed")
        lf, lf_type = linear_flutter_from(args.linear, SPEED_KEYS[d["param"]])
    b = None
    if args.semichords and "x" in dofs:
        chord = f.root_attr("chord", None)
        if chord is None:
            raise UsageError(f"--semichords: {f.path} has no root attribute chord")
        b = 0.5 * float(chord)

    axes = fig.subplots(len(dofs), 1, sharex=True, squeeze=False)[:, 0]
    lco = np.isin(d["verdict"], ("limit_cycle", "lock_in"))  # lock_in: a vortex model's LCO
    styles = {"up": ("^", "-", "tab:blue", "sweep up"),
              "down": ("v", "--", "tab:orange", "sweep down")}
    for ax, dof in zip(axes, dofs):
        amp = np.abs(d["amp"][dof])
        if dof == "theta":
            amp, label = np.degrees(amp), "pitch amplitude θ (deg)"
        elif b:
            amp, label = amp / b, "heave amplitude x/b"
        else:
            label = "heave amplitude x (m)"
        other_labelled = False
        for direction in ("up", "down"):
            rows = np.flatnonzero(d["direction"] == direction)  # in the order run
            if len(rows) == 0:
                continue
            marker, ls, colour, name = styles[direction]
            v, a, ok = d["value"][rows], amp[rows], lco[rows]
            ax.plot(v, a, ls=ls, color=colour, lw=1.2, alpha=0.8,
                    label=None if np.any(ok) else name)
            if np.any(ok):
                ax.plot(v[ok], a[ok], marker, color=colour, ms=6, lw=0, mec=colour,
                        mfc=colour if direction == "up" else "white", mew=1.3,
                        label=f"{name}: limit cycle")
            if np.any(~ok):
                ax.plot(v[~ok], a[~ok], "x", color="0.4", ms=5, lw=0, mew=1.2,
                        label=None if other_labelled else "no limit cycle (verdict)")
                other_labelled = True
        if lf is not None and np.isfinite(lf):
            unit = " m/s" if d["param"] == "flow.U" else ""
            name = f"linear {lf_type.replace('_', ' ')} speed {lf:.4g}{unit}"
            lo, hi = np.nanmin(d["value"]), np.nanmax(d["value"])
            if lo - 0.05 * (hi - lo) <= lf <= hi + 0.05 * (hi - lo):
                ax.axvline(lf, color="tab:red", ls=":", lw=1.6, label=name)
            else:  # a line there would squash the sweep: say where it is instead
                ax.plot([], [], ls="none", label=f"{name} (outside the sweep)")
        ax.set_ylabel(label, fontsize="small")
        ax.set_ylim(bottom=0)
        ax.grid(True, lw=0.4, alpha=0.5)
        handles, labels = ax.get_legend_handles_labels()
        order = sorted(range(len(labels)), key=lambda i: labels[i].startswith("no limit"))
        ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="upper left",
                  fontsize="x-small", framealpha=0.9)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
    axes[-1].set_xlabel(param_label(d))
    n_up = int(np.count_nonzero(d["direction"] == "up"))
    n_down = len(d["value"]) - n_up
    what = (f"bifurcation diagram\n{d['param']} sweep: {n_up} runs up"
            + (f", {n_down} down" if n_down else ""))
    if int(f.root_attr("continuation", 0) or 0):
        what += ", continuation"
    axes[0].set_title(args.title or f.title(what), fontsize="medium")
    return {"param": d["param"], "rows": int(len(d["value"])), "up": n_up, "down": n_down,
            "dofs": dofs, "limit_cycles": int(np.count_nonzero(lco)),
            "linear_flutter_speed": lf, "linear_flutter_type": lf_type if lf else None}

"""random: a run's measured random response against the linear prediction, for a kind = run
file with /statistics and the kind = random file of `aesim random` (--prediction).

Three panels for one channel (--channel, default theta): the measured Welch PSD (the run's
/statistics/psd) against the predicted G(f) = 2|H(i2πf)|² (/random/psd); the rate of
up-crossings of levels counted in the trajectory after the burn-in against Rice's curve
ν0 exp(−(a − μ)²/(2σ²)) of the prediction, with ±2√n/T Poisson bars; the histogram of the
channel after the burn-in against the Gaussian density of the prediction.
"""
import numpy as np

from .schema import AesimFile, InputError

KINDS = ("run",)


def add_arguments(p):
    p.add_argument("--prediction", required=True, metavar="RANDOM.h5",
                   help="the kind = random file of `aesim random` for the same scenario")
    p.add_argument("--channel", default="theta",
                   help="the channel to compare (a trajectory channel and a predicted output; "
                        "default theta)")
    p.add_argument("--levels", type=int, default=25, metavar="N",
                   help="levels at which up-crossings are counted (default 25, over ±3.5σ)")


def _prediction(path, channel):
    with AesimFile(path, "random --prediction", ("random",)) as g:
        names = g.strings("/random/output_names")
        if channel not in names:
            raise InputError(f"{path}: no predicted output {channel} "
                             f"(outputs: {', '.join(names)})")
        i = names.index(channel)
        out = {k: float(g.numbers(f"/random/outputs/{k}")[i])
               for k in ("mean", "std", "nu0", "std_rate")}
        out["f"] = g.numbers("/random/psd_frequency", shape=(None,))
        out["G"] = g.numbers("/random/psd", shape=(len(names), None))[i]
        return out


def plot(f, fig, args):
    pred = _prediction(args.prediction, args.channel)
    names = f.strings("/statistics/channels")
    if args.channel not in names:
        raise InputError(f"{f.path}: no statistics of {args.channel} (channels: "
                         f"{', '.join(names)})")
    i = names.index(args.channel)
    freq = f.numbers("/statistics/frequency", shape=(None,))
    psd = f.numbers("/statistics/psd", shape=(len(names), None))[i]
    std_meas = float(f.numbers("/statistics/summary/std")[i])
    std_se = float(f.numbers("/statistics/summary/std_se")[i])
    burn_in = float(f.attr("/statistics", "burn_in"))
    t = f.channel("time")
    y = f.channel(args.channel)[t >= burn_in - 1e-9]
    T = float(f.attr("/statistics", "record_length"))
    units = f.units(f"/trajectory/{args.channel}", "")
    mu, sd = pred["mean"], pred["std"]

    ax1, ax2, ax3 = fig.subplots(1, 3)
    ok = (freq > 0) & (psd > 0)
    ax1.loglog(freq[ok], psd[ok], lw=1, label="run (Welch)")
    sel = (pred["f"] >= freq[ok].min()) & (pred["f"] <= freq[ok].max()) if ok.any() else slice(None)
    ax1.loglog(pred["f"][sel], pred["G"][sel], lw=1.5, ls="--", label="linear prediction")
    ax1.set_xlabel("f (Hz)")
    ax1.set_ylabel(f"PSD ({units})²/Hz" if units else "PSD /Hz")
    ax1.legend(fontsize="small")

    levels = mu + sd * np.linspace(-3.5, 3.5, max(args.levels, 3))
    counts = np.array([np.count_nonzero((y[:-1] < a) & (y[1:] >= a)) for a in levels], float)
    rate = counts / T
    ax2.errorbar(levels, rate, yerr=2 * np.sqrt(counts) / T, fmt="o", ms=3, label="run (±2√n/T)")
    fine = mu + sd * np.linspace(-3.5, 3.5, 300)
    rice = pred["nu0"] * np.exp(-0.5 * ((fine - mu) / sd) ** 2)
    if np.all(np.isfinite(rice)):
        ax2.semilogy(fine, rice, label="Rice (prediction)")
    else:
        ax2.set_yscale("log")
    ax2.set_xlabel(f"level {args.channel} ({units})")
    ax2.set_ylabel("up-crossings per s")
    ax2.legend(fontsize="small")

    ax3.hist(y, bins=60, density=True, alpha=0.6, label="run")
    ax3.plot(fine, np.exp(-0.5 * ((fine - mu) / sd) ** 2) / (sd * np.sqrt(2 * np.pi)),
             label="Gaussian (prediction)")
    ax3.set_xlabel(f"{args.channel} ({units})")
    ax3.set_ylabel("probability density")
    ax3.legend(fontsize="small")
    fig.suptitle(args.title or f.title(f"{args.channel}: run std {std_meas:.4g} ± {3 * std_se:.2g}"
                                       f" (3 se), linear {sd:.4g}"))
    fig.tight_layout()
    return {"channel": args.channel, "std_measured": std_meas, "std_se": std_se,
            "std_predicted": sd, "levels": levels.tolist(), "rates": rate.tolist()}

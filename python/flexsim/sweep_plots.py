"""A sweep's plots (matplotlib PNG): each metric against each grid parameter; for Monte Carlo the
histogram of each metric and a scatter matrix of the dispersed parameters and the metrics.  A
metric's axis carries its unit (the output column's, docs/outputs.md); an axis whose values are
far from 1 is scaled by a power of ten named in its label ("final_pitch_err (1e-11 deg)"), never
by an offset text that would overlap its neighbours."""

import math
import os


def plot_sweep(df, spec, directory):
    """Writes the PNGs into directory; returns their paths.  Only the cases with status ok."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd
    from matplotlib.ticker import ScalarFormatter

    ok = df[df["status"] == "ok"]
    if ok.empty:
        return []
    os.makedirs(directory, exist_ok=True)
    written = []

    def save(fig, name, dpi=110):
        path = os.path.join(directory, name)
        fig.tight_layout()
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
        written.append(path)

    metrics = [m for m in spec.metrics if pd.api.types.is_numeric_dtype(ok[m])]

    def unit(m):   # a callable metric has no known unit
        return getattr(spec.metrics.get(m), "unit", "")

    def spec_of(m):
        return getattr(spec.metrics[m], "spec", m)

    for key in spec.grid:
        if not pd.api.types.is_numeric_dtype(ok[key]):
            continue
        for m in metrics:
            fig, ax = plt.subplots(figsize=(5, 3.5))
            if spec.vary:   # a grid with Monte Carlo: every sample, and the mean per grid value
                ax.plot(ok[key], ok[m], ".", alpha=0.3, label="samples")
                mean = ok.groupby(key)[m].mean()
                ax.plot(mean.index, mean.values, "o-", label="mean")
                ax.legend()
            else:
                s = ok.sort_values(key)
                ax.plot(s[key], s[m], "o-")
            ax.set_xlabel(key)
            ax.set_ylabel(f"{m} = {spec_of(m)}" + (f" ({unit(m)})" if unit(m) else ""))
            ax.ticklabel_format(axis="y", useOffset=False)
            ax.grid(True, alpha=0.3)
            save(fig, f"{m}_vs_{_file(key)}.png")
    if spec.vary:
        for m in metrics:
            fig, ax = plt.subplots(figsize=(5, 3.5))
            factor, label = _scale(ok[m], unit(m))
            ax.hist(ok[m].dropna() / factor, bins="auto")
            ax.set_xlabel(f"{m} = {spec_of(m)}{label}")
            ax.ticklabel_format(axis="x", useOffset=False)
            ax.set_ylabel("cases")
            u = f" {unit(m)}" if unit(m) else ""
            ax.set_title(f"{len(ok)} cases, mean {ok[m].mean():.4g}{u}, sd {ok[m].std():.3g}{u}", fontsize=9)
            save(fig, f"hist_{m}.png")
        table = {}
        for c in list(spec.vary) + metrics:
            factor, label = _scale(ok[c], unit(c) if c in metrics else "")
            table[_wrap(f"{c}{label}")] = ok[c] / factor
        size = min(2.0 * len(table), 11.0)   # inches: 880 px at most
        axes = pd.plotting.scatter_matrix(pd.DataFrame(table), figsize=(size, size), s=4,
                                          alpha=0.5, diagonal="hist")
        for ax in axes.flatten():
            for axis in (ax.xaxis, ax.yaxis):   # the outer axes' tick labels (the inner have none)
                if isinstance(axis.get_major_formatter(), ScalarFormatter):
                    axis.get_major_formatter().set_useOffset(False)
            ax.xaxis.label.set_size(7)
            ax.yaxis.label.set_size(7)
        save(axes[0, 0].get_figure(), "scatter_matrix.png", dpi=80)
    return written


def _scale(values, unit):
    """(factor, label): values / factor below 1e5 in magnitude and, unless all are 0, at least
    1e-3 at their largest (what matplotlib writes without an offset text); label
    " (1e-11 deg)", " (m)", " (1e6)" or "" for the axis name."""
    big = values.abs().max()
    e = math.floor(math.log10(big)) if big > 0 and math.isfinite(big) else 0
    if -3 <= e <= 4:
        return 1.0, f" ({unit})" if unit else ""
    return 10.0 ** e, f" (1e{e} {unit})" if unit else f" (1e{e})"


def _wrap(label, width=18):
    """A long axis name on two lines, broken after a '.' or before a ' (': in the scatter matrix
    the names of neighbouring panels would overlap."""
    if len(label) <= width:
        return label
    cuts = [i + 1 for i, ch in enumerate(label) if ch == "."] + [i for i, ch in enumerate(label) if ch == " "]
    cut = min(cuts, key=lambda i: abs(i - len(label) / 2), default=None)
    return label if cut is None else label[:cut] + "\n" + label[cut:].lstrip()


def _file(key):
    return "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in key).strip("_")

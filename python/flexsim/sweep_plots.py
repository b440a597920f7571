"""A sweep's plots (matplotlib PNG): each metric against each grid parameter; for Monte Carlo the
histogram of each metric and a scatter matrix of the dispersed parameters and the metrics."""

import os


def plot_sweep(df, spec, directory):
    """Writes the PNGs into directory; returns their paths.  Only the cases with status ok."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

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
            ax.set_ylabel(f"{m} = {spec.metrics[m].spec if hasattr(spec.metrics[m], 'spec') else m}")
            ax.grid(True, alpha=0.3)
            save(fig, f"{m}_vs_{_file(key)}.png")
    if spec.vary:
        for m in metrics:
            fig, ax = plt.subplots(figsize=(5, 3.5))
            ax.hist(ok[m].dropna(), bins="auto")
            ax.set_xlabel(m)
            ax.set_ylabel("cases")
            ax.set_title(f"{len(ok)} cases, mean {ok[m].mean():.4g}, sd {ok[m].std():.3g}", fontsize=9)
            save(fig, f"hist_{m}.png")
        cols = list(spec.vary) + metrics
        size = min(2.0 * len(cols), 11.0)   # inches: 880 px at most
        axes = pd.plotting.scatter_matrix(ok[cols], figsize=(size, size), s=4,
                                          alpha=0.5, diagonal="hist")
        for ax in axes.flatten():
            ax.xaxis.label.set_size(7)
            ax.yaxis.label.set_size(7)
        save(axes[0, 0].get_figure(), "scatter_matrix.png", dpi=80)
    return written


def _file(key):
    return "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in key).strip("_")

"""Plot helpers (matplotlib imported on call, Agg backend: no display needed)."""
from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_histories(time_s: np.ndarray, series: Mapping[str, np.ndarray], *, ylabel: str, title: str,
                   path: Path, xlabel: str = "time (s)") -> Path:
    """Line plot of several histories against time, saved to ``path`` (PNG)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 4))
    for label, y in series.items():
        ax.plot(time_s, y, label=label, lw=0.8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if len(series) > 1:
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)

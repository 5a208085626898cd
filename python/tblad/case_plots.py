"""Figures of a coupled run (the paper's Figs. 12–14, 17–18) and of a speed sweep (Figs. 15, 16, 19,
20). matplotlib (Agg) is imported on call; every axis carries its unit."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

import numpy as np

from .plots import _plt


def _pair(path: Path, t, left, right, titles, ylabels, suptitle):
    plt = _plt()
    fig, axs = plt.subplots(1, 2, figsize=(11, 3.8))
    for ax, y, ti, yl in zip(axs, (left, right), titles, ylabels):
        if y is None:
            ax.text(0.5, 0.5, "not in this model", ha="center", va="center", transform=ax.transAxes)
        else:
            ax.plot(t, y, lw=0.6)
        ax.set_title(ti)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
    fig.suptitle(suptitle)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_run(res: Any, out_dir: Path) -> list:
    """Writes fig12_deflection.png … fig18_safety.png into out_dir; returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    s = res.summary
    t = res["time"]
    ch = res.channels
    tag = f"{s['track']} track, {s['speed_kmh']:g} km/h"
    get = lambda k, scale=1.0: ch[k][0] * scale if k in ch else None  # noqa: E731
    paths = []
    p = out / "fig12_deflection.png"
    _pair(p, t, get("span1_mid_deflection", 1e3), get("span2_mid_deflection", 1e3),
          ("side span (span 1) mid-span", "middle span (span 2) mid-span"),
          ("deflection (mm, down +)",) * 2, f"Fig. 12: mid-span deflections, {tag}")
    paths.append(p)
    p = out / "fig13_deck_acc.png"
    _pair(p, t, get("deck_vertical_span1_acc", 100), get("deck_lateral_span1_acc", 100),
          ("vertical, side span mid-span at the track", "lateral, side span mid-span at the track"),
          ("acceleration (cm/s²)",) * 2, f"Fig. 13: deck accelerations, {tag}")
    paths.append(p)
    p = out / "fig14_sleeper_acc.png"
    _pair(p, t, get("sleeper_vertical_span1_acc", 100), get("sleeper_lateral_span1_acc", 100),
          ("sleeper vertical, side span mid-span", "sleeper lateral, side span mid-span"),
          ("acceleration (cm/s²)",) * 2, f"Fig. 14: ladder sleeper accelerations, {tag}")
    paths.append(p)
    az, ay = ch["carbody_acc_vertical"][0], ch["carbody_acc_lateral"][0]
    p = out / "fig17_carbody_acc.png"
    _pair(p, t, az[:, 0] * 100, ay[:, 0] * 100, ("vertical, first car", "lateral, first car"),
          ("acceleration (cm/s²)",) * 2, f"Fig. 17: car-body accelerations, {tag}")
    paths.append(p)
    zone = ch["safety_zone"][0] if "safety_zone" in ch else np.ones_like(ch["offload_factor"][0], bool)
    # shown while the wheel is in the evaluation zone (within 15 m of the bridge), as the maxima are
    off = np.where(zone, ch["offload_factor"][0], np.nan)
    qp = np.where(zone, ch["derailment_factor"][0], np.nan)
    # the first car's wheel with the worst offload, and the one with the worst derailment factor
    k_off = int(np.nanargmax(np.nanmax(off[:, :8], axis=0)))
    qpf = np.where(np.isfinite(qp), qp, np.nan)
    k_qp = int(np.nanargmax(np.nanmax(qpf[:, :8], axis=0)))
    p = out / "fig18_safety.png"
    _pair(p, t, off[:, k_off], qpf[:, k_qp],
          (f"offload factor ΔP/P, car 1 wheel {k_off}", f"derailment factor Q/P, car 1 wheel {k_qp}"),
          ("ΔP/P (–)", "Q/P (–)"), f"Fig. 18: safety indices, {tag}")
    paths.append(p)
    return paths


def plot_sweep(sweep: Mapping[str, Any], out_dir: Path) -> list:
    """Writes fig15 … fig20 of a sweep into out_dir; returns the paths."""
    plt = _plt()
    out = Path(out_dir)
    v = np.asarray(sweep["speeds_kmh"])
    tracks = [k for k in sweep if k != "speeds_kmh"]
    col = lambda tt, key: np.array([np.nan if r.get(key) is None else r[key] for r in sweep[tt]], float)  # noqa: E731
    paths = []

    def fig(name, panels, title):
        f, axs = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 3.8), squeeze=False)
        for ax, (series, ylabel) in zip(axs[0], panels):
            for label, y, style in series:
                ax.plot(v, y, style, label=label)
            ax.set_xlabel("train speed (km/h)")
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
            ax.legend()
        f.suptitle(title)
        f.tight_layout()
        p = out / name
        f.savefig(p, dpi=120)
        plt.close(f)
        paths.append(p)

    if "ladder" in sweep:
        fig("fig15_levels_sleeper_deck.png",
            [([("sleeper", col("ladder", "sleeper_level_db"), "o-"),
               ("deck", col("ladder", "deck_level_db"), "s-")], "max acceleration level (dB re 1e-6 m/s²)")],
            "Fig. 15: ladder track, side span mid-span")
    fig("fig16_deck_level.png",
        [([(f"{tt} track", col(tt, "deck_level_db"), "o-") for tt in tracks],
          "deck max acceleration level (dB re 1e-6 m/s²)")], "Fig. 16: deck, side span mid-span")
    fig("fig19_carbody_acc.png",
        [([(tt, col(tt, "carbody_acc_vertical_max_ms2") * 100, "o-") for tt in tracks], "vertical max (cm/s²)"),
         ([(tt, col(tt, "carbody_acc_lateral_max_ms2") * 100, "o-") for tt in tracks], "lateral max (cm/s²)")],
        "Fig. 19: car-body accelerations")
    fig("fig20_safety.png",
        [([(tt, col(tt, "offload_factor_max"), "o-") for tt in tracks], "max offload factor ΔP/P (–)"),
         ([(tt, col(tt, "derailment_factor_max"), "o-") for tt in tracks], "max derailment factor Q/P (–)")],
        "Fig. 20: safety indices")
    return paths

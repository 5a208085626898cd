#!/usr/bin/env python3
"""The tables of docs/validation.md §7 from a 10-seed study of the case study.

A study (`tblad sweep examples/paper_ladder.json --speeds 40:100:10 --seeds 10 --seed0 1 --workers 2
--out DIR`) stores one summary per run in DIR/runs. This tool

* extracts from them the numbers §7 uses, one row per run, into a small CSV
  (`--runs DIR --write-data FILE`; the repository keeps the study behind §7 in
  tests/python/data/study_metro_10_seeds.csv), and
* prints §7's tables and statements from such a CSV (`--data FILE`): the level differences per
  speed (mean ± standard deviation over the seeds, ddof = 1, as `tblad.study`), the 1/3-octave
  differences at 80 km/h, the vehicle and bridge maxima at 80 km/h against the paper, the trends over
  speed.

tests/python/test_study_tables.py checks that validation.md holds what this tool prints from the
stored CSV, and that the stored runs are what the code gives (one run rerun).

    python3 tools/study_tables.py --runs /tmp/study/runs --write-data tests/python/data/study_metro_10_seeds.csv
    python3 tools/study_tables.py --data tests/python/data/study_metro_10_seeds.csv
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path
from typing import Dict, List, Sequence, Tuple

import numpy as np

DECK, SLEEPER = "deck.vertical.span1", "sleeper.vertical.span1"
METRICS = ("overall_max_1s_db", "overall_event_db", "max_band_1s_db", "vlz_max_1s_db",
           "running_rms_rect_max_db", "peak_db")
SCALARS = ("unconverged_steps", "contact_losses", "span1_mid_deflection_max_mm",
           "span2_mid_deflection_max_mm", "deck_acc_vertical_max_ms2", "deck_acc_lateral_max_ms2",
           "carbody_acc_vertical_max_ms2", "carbody_acc_lateral_max_ms2", "offload_factor_max",
           "derailment_factor_max", "deck_level_db", "sleeper_level_db")
BANDS_HZ = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5,
            40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0)

# the paper's values (its Table 3 and Figs. 10-15 as printed; docs/validation.md §7)
PAPER = {"span1_mid_deflection_max_mm": 1.75, "span2_mid_deflection_max_mm": 1.02,
         "deck_acc_vertical_max_ms2": 0.232, "deck_acc_lateral_max_ms2": 0.4506,
         "carbody_acc_vertical_max_ms2": 0.2459, "carbody_acc_lateral_max_ms2": 0.1788,
         "offload_factor_max": 0.45, "derailment_factor_max": 0.493}
MAXIMA_ROWS = (("max mid-span deflection, side span (mm)", "span1_mid_deflection_max_mm", 3),
               ("max mid-span deflection, middle span (mm)", "span2_mid_deflection_max_mm", 3),
               ("max deck acceleration, side span, vertical (m/s²)", "deck_acc_vertical_max_ms2", 3),
               ("max deck acceleration, side span, lateral (m/s²)", "deck_acc_lateral_max_ms2", 3),
               ("max car-body acceleration, vertical (m/s²)", "carbody_acc_vertical_max_ms2", 3),
               ("max car-body acceleration, lateral (m/s²)", "carbody_acc_lateral_max_ms2", 3),
               ("max offload factor ΔP/P", "offload_factor_max", 3),
               ("max derailment factor Q/P", "derailment_factor_max", 3))
LEVEL_ROWS = (("deck, slab − ladder, chosen level [paper: 6–10]", "slab-ladder", "overall_max_1s_db"),
              ("deck, slab − ladder, 1–200 Hz over the whole event", "slab-ladder", "overall_event_db"),
              ("deck, slab − ladder, maximum band level", "slab-ladder", "max_band_1s_db"),
              ("deck, slab − ladder, VLz,max (Wk)", "slab-ladder", "vlz_max_1s_db"),
              ("deck, slab − ladder, unfiltered running RMS (1 s)", "slab-ladder", "running_rms_rect_max_db"),
              ("deck, slab − ladder, peak (low-passed at 224 Hz)", "slab-ladder", "peak_db"),
              ("ladder, sleeper − deck, chosen level [paper: 25–35 at 40–80]", "sleeper-deck", "overall_max_1s_db"),
              ("ladder, sleeper − deck, VLz,max", "sleeper-deck", "vlz_max_1s_db"),
              ("ladder, sleeper − deck, unfiltered running RMS", "sleeper-deck", "running_rms_rect_max_db"),
              ("ladder, deck chosen level", "ladder", "overall_max_1s_db"),
              ("slab, deck chosen level", "slab", "overall_max_1s_db"))


def _columns() -> List[str]:
    cols = ["track", "speed_kmh", "seed"] + list(SCALARS)
    for probe in (DECK, SLEEPER):
        cols += [f"{probe}.{m}" for m in METRICS]
        cols += [f"{probe}.band_{f:g}_hz" for f in BANDS_HZ]
    return cols


def extract(runs_dir: Path) -> List[Dict[str, object]]:
    """One row per run summary (runs_dir/*.json) with the numbers §7 uses."""
    rows = []
    for f in sorted(runs_dir.glob("*.json")):
        s = json.loads(f.read_text())  # the run's summary, its seed added by tblad.study
        if "error" in s or "levels" not in s or "seed" not in s:
            raise SystemExit(f"{f}: not a completed run's summary with its seed")
        row: Dict[str, object] = {"track": s["track"], "speed_kmh": float(s["speed_kmh"]), "seed": int(s["seed"])}
        for k in SCALARS:
            row[k] = s[k]
        for probe in (DECK, SLEEPER):
            lv = s["levels"].get(probe)
            for m in METRICS:
                row[f"{probe}.{m}"] = "" if lv is None else lv[m]
            nominal = [] if lv is None else lv["third_octave"]["nominal_hz"]
            if lv is not None and tuple(nominal) != BANDS_HZ:
                raise SystemExit(f"{f}: unexpected bands {nominal}")
            for i, fb in enumerate(BANDS_HZ):
                row[f"{probe}.band_{fb:g}_hz"] = "" if lv is None else lv["third_octave"]["max_1s_db"][i]
        rows.append(row)
    return rows


def write_data(rows: Sequence[Dict[str, object]], path: Path) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    with tmp.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=_columns(), lineterminator="\n")
        w.writeheader()
        for r in sorted(rows, key=lambda r: (r["track"], r["speed_kmh"], r["seed"])):
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})
    tmp.replace(path)


def read_data(path: Path) -> Dict[Tuple[str, float, int], Dict[str, float]]:
    out = {}
    with path.open() as fh:
        for r in csv.DictReader(fh):
            key = (r["track"], float(r["speed_kmh"]), int(r["seed"]))
            out[key] = {k: (float(v) if v != "" else float("nan")) for k, v in r.items()
                        if k not in ("track", "speed_kmh", "seed")}
    return out


class Study:
    """The stored runs, by track, speed and seed."""

    def __init__(self, runs: Dict[Tuple[str, float, int], Dict[str, float]]):
        self.runs = runs
        self.speeds = sorted({k[1] for k in runs})
        self.seeds = sorted({k[2] for k in runs})
        for t in ("ladder", "slab"):
            for v in self.speeds:
                for s in self.seeds:
                    if (t, v, s) not in runs:
                        raise SystemExit(f"the study lacks the run {t}, {v:g} km/h, seed {s}")

    def values(self, what: str, metric: str, speed: float) -> np.ndarray:
        """Per seed: 'ladder' / 'slab' (the deck's metric), 'slab-ladder' (deck), 'sleeper-deck'
        (ladder), or a scalar key of a track ('ladder:offload_factor_max')."""
        r = self.runs
        if what in ("ladder", "slab"):
            return np.array([r[what, speed, s][f"{DECK}.{metric}"] for s in self.seeds])
        if what == "slab-ladder":
            return np.array([r["slab", speed, s][f"{DECK}.{metric}"] - r["ladder", speed, s][f"{DECK}.{metric}"]
                             for s in self.seeds])
        if what == "sleeper-deck":
            return np.array([r["ladder", speed, s][f"{SLEEPER}.{metric}"] - r["ladder", speed, s][f"{DECK}.{metric}"]
                             for s in self.seeds])
        track, key = what.split(":")
        return np.array([r[track, speed, s][key] for s in self.seeds])


def mean_std(a: np.ndarray, digits: int = 1) -> str:
    return f"{a.mean():.{digits}f} ± {a.std(ddof=1):.{digits}f}".replace("-", "−")


def _signed(x: float, digits: int = 1) -> str:
    return f"{x:.{digits}f}".replace("-", "−")


def level_table(st: Study) -> List[str]:
    head = "| speed (km/h) | " + " | ".join(f"{v:g}" for v in st.speeds) + " |"
    lines = [head, "|---|" + "---|" * len(st.speeds)]
    for label, what, metric in LEVEL_ROWS:
        lines.append(f"| {label} | " + " | ".join(mean_std(st.values(what, metric, v)) for v in st.speeds) + " |")
    return lines


def maxima_table(st: Study, speed: float = 80.0) -> List[str]:
    lines = ["| quantity | paper (ladder) | tblad ladder | tblad slab | tblad ladder / paper |",
             "|---|---|---|---|---|"]
    for label, key, d in MAXIMA_ROWS:
        cells = []
        for t in ("ladder", "slab"):
            a = st.values(f"{t}:{key}", "", speed)
            cells.append(f"{a.mean():.{d}f} ± {a.std(ddof=1):.{d}f} ({a.max():.{d}f})")
        ratio = st.values(f"ladder:{key}", "", speed).mean() / PAPER[key]
        lines.append(f"| {label} | {PAPER[key]:g} | {cells[0]} | {cells[1]} | {ratio:.2f} |")
    return lines


def spectrum_table(st: Study, speed: float = 80.0) -> List[str]:
    """Per band: slab − ladder on the deck and sleeper − deck on the ladder, mean ± std over seeds."""
    lines = ["| band (Hz) | " + " | ".join(f"{f:g}" for f in BANDS_HZ) + " |",
             "|---|" + "---|" * len(BANDS_HZ)]
    for label, a, b in (("deck, slab − ladder", ("slab", DECK), ("ladder", DECK)),
                        ("ladder, sleeper − deck", ("ladder", SLEEPER), ("ladder", DECK))):
        cells = []
        for f in BANDS_HZ:
            col = f"band_{f:g}_hz"
            d = np.array([st.runs[a[0], speed, s][f"{a[1]}.{col}"] - st.runs[b[0], speed, s][f"{b[1]}.{col}"]
                          for s in st.seeds])
            cells.append(mean_std(d))
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return lines


def statements(st: Study) -> Dict[str, str]:
    """The numbers §7's prose quotes, formatted as it prints them."""
    means = lambda what, metric: np.array([st.values(what, metric, v).mean() for v in st.speeds])
    stds = lambda what, metric: np.array([st.values(what, metric, v).std(ddof=1) for v in st.speeds])
    low = [v for v in st.speeds if v <= 80.0]
    sd = np.array([st.values("sleeper-deck", "overall_max_1s_db", v).mean() for v in low])
    iso = means("slab-ladder", "overall_max_1s_db")
    spread = stds("slab-ladder", "overall_max_1s_db")
    off = np.array([st.values("slab:offload_factor_max", "", v).mean() - st.values("ladder:offload_factor_max", "", v).mean()
                    for v in st.speeds])
    qp = np.array([st.values("slab:derailment_factor_max", "", v).mean() - st.values("ladder:derailment_factor_max", "", v).mean()
                   for v in st.speeds])
    cb = np.array([st.values("ladder:carbody_acc_vertical_max_ms2", "", v).mean() - st.values("slab:carbody_acc_vertical_max_ms2", "", v).mean()
                   for v in st.speeds])
    vlz = means("slab-ladder", "vlz_max_1s_db")
    runs = list(st.runs.values())
    # the 80 km/h spectra: where the ladder's deck is louder (8-25 Hz) and quieter (31.5-200 Hz)
    band = lambda a, b, f, v=80.0: np.array([st.runs[a[0], v, s][f"{a[1]}.band_{f:g}_hz"]
                                             - st.runs[b[0], v, s][f"{b[1]}.band_{f:g}_hz"] for s in st.seeds]).mean()
    louder = [band(("slab", DECK), ("ladder", DECK), f) for f in BANDS_HZ if 8.0 <= f <= 25.0]
    quieter = [band(("slab", DECK), ("ladder", DECK), f) for f in BANDS_HZ if f >= 31.5]
    above = [band(("ladder", SLEEPER), ("ladder", DECK), f) for f in BANDS_HZ if f >= 25.0]
    ratio = {k: st.values(f"ladder:{k}", "", 80.0).mean() / PAPER[k] for k in PAPER}
    vehicle = [ratio[k] for k in ("carbody_acc_vertical_max_ms2", "carbody_acc_lateral_max_ms2",
                                  "offload_factor_max", "derailment_factor_max")]
    lateral = st.values("ladder:deck_acc_lateral_max_ms2", "", 80.0).mean()
    return {
        "runs": f"{len(runs)} runs",
        "unconverged": f"{int(sum(r['unconverged_steps'] for r in runs))} unconverged steps",
        "contact losses": f"{int(sum(r['contact_losses'] for r in runs))} contact losses",
        "isolation range": f"{iso.min():.1f}–{iso.max():.1f} dB",
        "isolation spread": f"{spread.min():.1f}–{spread.max():.1f} dB",
        "sleeper range 40-80": f"{sd.min():.1f}–{sd.max():.1f} dB",
        "vlz range": f"{_signed(vlz.min())} to {'+' if vlz.max() > 0 else ''}{_signed(vlz.max())} dB",
        "offload lower on the ladder": "every speed" if np.all(off > 0) else "not at every speed",
        "offload difference": f"{off[0]:.2f} at {st.speeds[0]:g} km/h to {off[-1]:.2f} at {st.speeds[-1]:g} km/h",
        "derailment within": f"within {np.abs(qp).max():.3f}",
        "carbody ladder minus slab": f"{cb.min():.3f}–{cb.max():.3f} m/s²" if np.all(cb > 0) else "not higher at every speed",
        "ladder louder at 8-25 Hz": (f"louder by {-max(louder):.1f}–{-min(louder):.1f} dB" if max(louder) < 0
                                     else "not louder in every band of 8-25 Hz"),
        "ladder quieter from 31.5 Hz": (f"quieter by {min(quieter):.1f}–{max(quieter):.1f} dB" if min(quieter) > 0
                                        else "not quieter in every band from 31.5 Hz"),
        "sleeper above the deck from 25 Hz": f"{min(above):.0f}–{max(above):.0f} dB above",
        "side span": f"side span within {100 * abs(1 - ratio['span1_mid_deflection_max_mm']):.0f} %",
        "middle span": f"middle span {100 * (1 - ratio['span2_mid_deflection_max_mm']):.0f} % low",
        "deck vertical": f"{ratio['deck_acc_vertical_max_ms2']:.2f} of the paper's",
        "deck lateral": f"{ratio['deck_acc_lateral_max_ms2']:.2f} of the paper's",
        "deck lateral if swapped": f"{lateral:.3f} against 0.232, {lateral / 0.232:.2f}",
        "vehicle below the paper": f"{1 / max(vehicle):.0f}–{1 / min(vehicle):.0f} times below",
    }


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--runs", type=Path, help="a study's runs folder (one summary JSON per run)")
    g.add_argument("--data", type=Path, help="a CSV written by --write-data")
    ap.add_argument("--write-data", type=Path, help="with --runs: write the extracted CSV here")
    a = ap.parse_args(argv)
    if a.runs is not None:
        rows = extract(a.runs)
        if a.write_data is None:
            ap.error("--runs needs --write-data")
        write_data(rows, a.write_data)
        print(f"wrote {len(rows)} runs to {a.write_data}")
        return 0
    st = Study(read_data(a.data))
    for block in (level_table(st), spectrum_table(st), maxima_table(st)):
        print("\n".join(block) + "\n")
    for k, v in statements(st).items():
        print(f"{k}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

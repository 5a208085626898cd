"""The same study run serially and on a local Dask cluster, in one process run.

Prints the wall time of each, their ratio (serial / Dask), whether every run's numbers are
identical (the summaries without wall times and provenance), the mean run wall of each pass (their
ratio is what two runs at once cost each other: memory bandwidth, the scheduler's own work), where
the Dask pass's time went (the cluster's start, the runs, the tail where one worker runs alone, the
shutdown: the study's provenance ``dask``), the CPU time and page faults per run of each pass (the
serial process's, the workers' summed), the bridge and track models built (each process builds them
once per study: tblad.model_cache) and the peak memory: this process's and the largest worker's
(resource.getrusage ru_maxrss; the workers are the fork server's children, not this process's, so
each reports its own).

    python3 bench/bench_study.py                       # 3 speeds x 2 tracks x 5 seeds, 6 cars
    python3 bench/bench_study.py --preset 140          # 7 speeds x 2 tracks x 10 seeds, 1 car
    python3 bench/bench_study.py --cars 1 --seeds 1    # a quick look
    python3 bench/bench_study.py --preset 140 --breakdown   # where one run's time goes, per speed

``--preset 140`` is the 140-run study (40, 50, ..., 100 km/h x ladder, slab x seeds 1-10) of
examples/paper_ladder_tbt3352.json (the TB/T 3352 geometry, corresponding contact, dt = 1 ms) with
a 1-car train: 1-2 s a run on this 2-core machine, so both passes fit in 4-8 minutes (bench/README.md).

The Dask run includes the cluster's start (the fork server's imports, with this process's first
run meanwhile) and its shutdown: that is what a user of ``--workers`` waits for. Wall times and
their ratio need an idle machine (``uptime`` before and after); the CPU times per run do not.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_NOT_RESULTS = {"wall_s", "loop_wall_s", "setup_wall_s", "provenance"}
#: Named studies: speeds (km/h), tracks, seeds 1 … N, cars.
PRESETS = {"140": {"speeds": "40,50,60,70,80,90,100", "tracks": "ladder,slab", "seeds": 10, "cars": 1}}


def _records(out: Path) -> dict:
    return {p.name: {k: v for k, v in json.loads(p.read_text()).items() if k not in _NOT_RESULTS}
            for p in sorted((out / "runs").glob("*.json"))}


def _mean_run_wall(out: Path) -> float:
    """The mean of the runs' ``wall_s`` (build and simulation of one run, s)."""
    w = [json.loads(p.read_text())["wall_s"] for p in (out / "runs").glob("*.json")]
    return sum(w) / len(w) if w else float("nan")


def _breakdown(case: str, speeds, track: str, seed: int, kw: dict) -> None:
    """One run per speed in this process, each phase timed: the case's build (bridge, track, train,
    irregularity, options; the bridge and track from the study's cache after the first run), the
    core's setup (assembly, factorisation, the rails' continuation, the static start) and time loop,
    the post-processing (levels, evaluations, summary) and the record's write."""
    import uuid

    from tblad import _core, model_cache, output, study
    from tblad import case_study as cs
    c = cs.load_case(case)
    print(f"breakdown (s), {track}, seed {seed}, in this process, the model cache active:")
    print(f"{'km/h':>6} {'build':>7} {'setup':>7} {'loop':>7} {'post':>7} {'write':>7} {'total':>7}")
    with tempfile.TemporaryDirectory(prefix="bench_breakdown_") as tmp, \
            model_cache.active(f"bench-{uuid.uuid4().hex}"):
        for v in speeds:
            cc = study._with_seed(c, seed)
            t0 = time.perf_counter()
            cm = cs.build_case(cc, track_type=track, speed_kmh=v, **kw)
            t1 = time.perf_counter()
            r = _core.simulate_coupled(cm.track, cm.train, cm.irregularity, cm.options)
            t2 = time.perf_counter()
            res = cs._postprocess(cm, r, t2 - t0)
            res.summary["provenance"] = output.provenance(cc, {"speed_kmh": v})
            t3 = time.perf_counter()
            output.atomic_write_json(Path(tmp) / f"{v:g}.json", res.summary, indent=1)
            t4 = time.perf_counter()
            print(f"{v:6g} {t1 - t0:7.3f} {r.setup_seconds:7.3f} {r.wall_seconds:7.3f} {t3 - t2:7.3f} "
                  f"{t4 - t3:7.3f} {t4 - t0:7.3f}", flush=True)
        print(f"model cache: {model_cache.stats()['builds']} built, {model_cache.stats()['hits']} served")
    model_cache.clear()


def _cpu_per_run(case: str, k: int, kw: dict) -> tuple:
    """CPU time (user + sys, s) and wall per run of ``k`` runs in this process (ladder, 80 km/h,
    seeds 1 … k), after one warm-up run (imports, the bridge and track built into the cache)."""
    import uuid

    from tblad import case_study as cs
    from tblad import model_cache, study
    c = cs.load_case(case)
    with model_cache.active(f"bench-{uuid.uuid4().hex}"):
        cs.run_case(study._with_seed(c, k + 1), speed_kmh=80.0, track_type="ladder", **kw)
        r0, t0 = resource.getrusage(resource.RUSAGE_SELF), time.perf_counter()
        for s in range(1, k + 1):
            cs.run_case(study._with_seed(c, s), speed_kmh=80.0, track_type="ladder", **kw)
        r1, t1 = resource.getrusage(resource.RUSAGE_SELF), time.perf_counter()
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return cpu / k, (t1 - t0) / k


def _contention(case: str, k: int, kw: dict) -> None:
    """The CPU time per run of one process alone and of two processes at once. Two runs sharing
    the memory system show as more CPU time per run (stalls count as CPU time), which other load on
    the machine changes much less than it changes the walls: a measure of what the two workers cost
    each other that a busy machine can still give."""
    import multiprocessing as mp
    ctx = mp.get_context("spawn")
    with ctx.Pool(1) as pool:
        alone = pool.apply(_cpu_per_run, (case, k, kw))
    with ctx.Pool(2) as pool:
        both = [r.get() for r in [pool.apply_async(_cpu_per_run, (case, k, kw)) for _ in range(2)]]
    print(f"CPU per run ({k} runs, ladder, 80 km/h): alone {alone[0]:.3f} s (wall {alone[1]:.3f} s); "
          f"two at once {both[0][0]:.3f} / {both[1][0]:.3f} s (wall {both[0][1]:.3f} / {both[1][1]:.3f} s); "
          f"CPU ratio x{(both[0][0] + both[1][0]) / 2 / alone[0]:.3f}, load {os.getloadavg()[0]:.2f}")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                epilog="--preset 140: 7 speeds (40-100 km/h) x ladder, slab x seeds 1-10 = "
                                       "140 runs of examples/paper_ladder_tbt3352.json (TB/T 3352 geometry, "
                                       "corresponding contact, dt 1 ms) with 1 car, both passes 4-8 min on "
                                       "2 idle cores; its options are overridden by any given explicitly.")
    p.add_argument("--preset", choices=sorted(PRESETS), default=None,
                   help="a named study (140: the 140-run study with 1 car)")
    p.add_argument("--case", default=str(ROOT / "examples" / "paper_ladder_tbt3352.json"))
    p.add_argument("--speeds", default=None, help="km/h, comma list (default 60,80,100)")
    p.add_argument("--tracks", default=None, help="comma list (default ladder,slab)")
    p.add_argument("--seeds", type=int, default=None, help="seeds 1 … N (default 5)")
    p.add_argument("--cars", type=int, default=None, help="cars (default the case's)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--breakdown", action="store_true",
                   help="only time the phases of one run per speed (first track, seed 1) in this process")
    p.add_argument("--contention", type=int, default=None, metavar="K",
                   help="only compare the CPU time per run of K runs in one process alone and in two "
                        "processes at once (a measure a loaded machine still gives)")
    a = p.parse_args()
    pre = PRESETS.get(a.preset, {})
    speeds_s = a.speeds or pre.get("speeds", "60,80,100")
    tracks_s = a.tracks or pre.get("tracks", "ladder,slab")
    n_seeds = a.seeds if a.seeds is not None else pre.get("seeds", 5)
    cars = a.cars if a.cars is not None else pre.get("cars")
    from tblad import study

    speeds = [float(v) for v in speeds_s.split(",")]
    tracks = tracks_s.split(",")
    seeds = list(range(1, n_seeds + 1))
    kw = {} if cars is None else {"n_cars": cars}
    if a.breakdown:
        _breakdown(a.case, speeds, tracks[0], 1, kw)
        return 0
    if a.contention is not None:
        _contention(a.case, a.contention, kw)
        return 0
    n = len(speeds) * len(tracks) * len(seeds)
    print(f"study: {Path(a.case).name}, speeds {speeds} km/h x tracks {tracks} x seeds {seeds}"
          f"{'' if cars is None else f', {cars} car(s)'} = {n} runs; "
          f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, load {os.getloadavg()[0]:.2f}",
          flush=True)
    with tempfile.TemporaryDirectory(prefix="bench_study_") as tmp:
        tmp = Path(tmp)
        u0, t0 = resource.getrusage(resource.RUSAGE_SELF), time.perf_counter()
        ss = study.run_study(a.case, speeds, tracks, seeds, workers=1, out_dir=tmp / "serial", progress=False, **kw)
        t_serial = time.perf_counter() - t0
        u1 = resource.getrusage(resource.RUSAGE_SELF)
        cpu_serial = (u1.ru_utime - u0.ru_utime) + (u1.ru_stime - u0.ru_stime)
        faults_serial = u1.ru_minflt - u0.ru_minflt
        print(f"serial:           {t_serial:8.1f} s  ({t_serial / n:.2f} s per run), load {os.getloadavg()[0]:.2f}",
              flush=True)
        t0 = time.perf_counter()
        sd = study.run_study(a.case, speeds, tracks, seeds, workers=a.workers, out_dir=tmp / "dask",
                             progress=False, **kw)
        t_dask = time.perf_counter() - t0
        print(f"Dask, {a.workers} workers:  {t_dask:8.1f} s  ({t_dask / n:.2f} s per run, cluster start "
              f"included), load {os.getloadavg()[0]:.2f}")
        print(f"ratio serial/Dask: {t_serial / t_dask:.2f}")
        ws, wd = _mean_run_wall(tmp / "serial"), _mean_run_wall(tmp / "dask")
        print(f"mean run wall (build + simulation, without the post-processing): serial {ws:.3f} s, "
              f"Dask {wd:.3f} s (x{wd / ws:.3f})")
        tm = sd["provenance"].get("dask", {})
        if tm:
            rest = t_dask - tm["start_s"] - tm["runs_s"] - tm["close_s"]
            print(f"Dask pass: cluster start {tm.get('cluster_start_s', float('nan')):.2f} s (with "
                  f"{tm['runs_here']} run in this process meanwhile), runs handed out after {tm['start_s']:.2f} s, "
                  f"runs {tm['runs_s']:.1f} s (serial / "
                  f"{a.workers}: {t_serial / a.workers:.1f} s), of which the tail (one worker alone) "
                  f"{tm['tail_s']:.2f} s, shutdown {tm['close_s']:.2f} s, the rest (statistics, files) "
                  f"{rest:.2f} s")
            nw = n - tm["runs_here"]  # the runs the workers did
            print(f"CPU per run (user + system): serial {cpu_serial / n:.3f} s, Dask workers "
                  f"{tm['worker_cpu_s'] / nw:.3f} s (x{tm['worker_cpu_s'] / nw / (cpu_serial / n):.3f}; the "
                  f"workers' {nw} runs); minor page faults per run: serial {faults_serial / n:.0f}, Dask "
                  f"workers {tm['worker_minor_faults'] / nw:.0f}")
        for name, st in (("serial", ss), ("Dask", sd)):
            mc = st["provenance"].get("model_cache", {})
            print(f"models ({name}): {mc.get('bridge_and_track_builds')} built, "
                  f"{mc.get('served_from_cache')} served from the cache")
        rs, rd = _records(tmp / "serial"), _records(tmp / "dask")
        same = rs == rd and len(rs) == n
        print(f"numbers identical: {same} ({len(rs)} run records compared, wall times and provenance left out)")
    # ru_maxrss is in KiB on Linux
    self_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    worker_mb = sd["provenance"].get("dask", {}).get("worker_max_rss_mib", float("nan"))
    print(f"peak memory: this process {self_mb:.0f} MiB, largest Dask worker {worker_mb:.0f} MiB")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

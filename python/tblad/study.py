"""Studies of a case over speeds × track types × irregularity seeds, with statistics per point.

One random irregularity sample of a few hundred metres decides a single speed's levels by several
dB, so conclusions rest on many seeds: :func:`run_study` runs every (track, speed, seed), stores each
run's summary as it finishes (``runs/<track>_<speed>kmh_seed<seed>.json``, written to a temporary
file and renamed, so a half-written run is never taken as done; a rerun skips what is stored, and a
record that does not read back whole is run again), and reduces them to mean, standard deviation,
minimum, maximum and the 95 % quantile per point — of every summary number, of the slab − ladder
and sleeper − deck level differences (per seed, then the statistics) and of the 1/3-octave spectra.

The runs go in this process (``workers=1``), on a local Dask cluster of ``workers`` processes
(one thread each; forked from a fork server that has imported the run's modules, with the Dask
settings of :data:`LOCAL_CLUSTER_CONFIG`; while it starts, this process runs the study's first run),
or on a running Dask scheduler (``scheduler="tcp://host:8786"``; its workers must have tblad
installed). The study's provenance ``dask`` says where the time went (docs/outputs.md). A
progress bar (tqdm, on stderr, only when it is a terminal) counts the runs done and failed with
the ETA. A run that fails is recorded with its error
(``runs/<key>.error.json``), the others go on; a rerun tries it again.

Every process that runs a study's runs (this one, or each Dask worker) builds the bridge (frame
model and modes) and the track–bridge models once and keeps them for the study's other runs
(:mod:`tblad.model_cache`; the numbers are those of a fresh build, bit for bit), so that the serial
and the parallel path do the same work per run. The runs go seed by seed and, within a seed, the
slowest speed (the most steps) first, so that two workers end a study on its shortest runs.

With ``out_dir`` the study writes ``study.json`` (the statistics), ``study.nc`` (per-run values on
track × speed × seed and the statistics on track × speed × statistic, netCDF4) and
``study_runs.csv`` (one row per run), each atomically, with the provenance; ``study_manifest.json``
holds the case's SHA-256 and the run options, so that a folder is only resumed by the same study.

Command line (``tblad sweep``)::

    tblad sweep CASE --speeds 40:100:10 --seeds 10 --workers 2 --out out/sweep
"""
from __future__ import annotations

import contextlib
import copy
import json
import logging
import os
import shutil
import sys
import time
import traceback
import uuid
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import output

__all__ = ["run_study", "study_statistics", "study_dataset", "write_study", "LEVEL_METRICS", "STATISTICS"]

#: Level definitions (keys of a summary's ``levels.<probe>``) whose differences are reported.
LEVEL_METRICS = ("overall_max_1s_db", "overall_event_db", "vlz_max_1s_db", "max_band_1s_db",
                 "running_rms_rect_max_db", "peak_db")
#: The statistics over seeds of every point (keys of :func:`study_statistics`' entries).
STATISTICS = ("n", "mean", "std", "min", "max", "q95")
_DECK = "deck.vertical.span1"
_SLEEPER = "sleeper.vertical.span1"
_MANIFEST = "study_manifest.json"
_MANIFEST_FORMAT = 1


def _with_seed(case: Mapping[str, Any], seed: int) -> Dict[str, Any]:
    """The case with every irregularity's seed (case-wide and per track) set to ``seed``."""
    c = copy.deepcopy(dict(case))
    irrs = [c["irregularity"]] + [t["irregularity"] for t in c["tracks"].values()
                                 if isinstance(t, dict) and isinstance(t.get("irregularity"), dict)]
    for irr in irrs:
        # a random sample (it has a seed, or a PSD other than "none"); measured and smooth profiles have none
        if "seed" in irr or (irr.get("psd") not in (None, "none") and "measured_csv" not in irr):
            irr["seed"] = int(seed)
        if isinstance(irr.get("roughness"), dict) and "seed" in irr["roughness"]:
            irr["roughness"]["seed"] = int(seed)
    return c


def _run_one(case: Mapping[str, Any], track: str, speed: float, seed: int, kw: Mapping[str, Any],
             scope: Optional[str] = None):
    from . import case_study as cs
    from . import model_cache
    # the bridge and the track model are built once per process and study (tblad.model_cache):
    # the serial path and each Dask worker do the same work per run
    with model_cache.active(scope) if scope else contextlib.nullcontext():
        res = cs.run_case(_with_seed(case, seed), speed_kmh=speed, track_type=track, **kw)
    s = dict(res.summary)
    s["seed"] = int(seed)
    return s


def _run_one_safe(case: Mapping[str, Any], track: str, speed: float, seed: int,
                  kw: Mapping[str, Any], scope: Optional[str] = None) -> Tuple[str, Any]:
    """("ok", summary) or ("error", message): a run's failure is a record, not the study's end.
    Runs in the worker (Dask) or in this process; only interruption (KeyboardInterrupt) passes.
    ``scope``: the study's name for the per-process model cache (None: nothing cached)."""
    try:
        return "ok", _run_one(case, track, speed, seed, kw, scope)
    except Exception as e:  # noqa: BLE001 — any failure of one run is recorded with its message
        tb = traceback.format_exception(type(e), e, e.__traceback__)
        return "error", {"message": f"{type(e).__name__}: {e}" if not isinstance(e, (ValueError, RuntimeError))
                         else str(e), "type": type(e).__name__, "traceback": "".join(tb[-3:])}


def _cache_counts(scope: str, release: bool = False) -> Dict[str, int]:
    """This process's model-cache builds and hits for the study ``scope`` (zeros for another's);
    ``release``: the study's models are then dropped (a long-lived worker does not keep them)."""
    from . import model_cache
    st = model_cache.stats()
    mine = st["scope"] == scope
    if mine and release:
        model_cache.clear()
    return {"builds": st["builds"], "hits": st["hits"]} if mine else {"builds": 0, "hits": 0}


def _process_usage() -> Dict[str, float]:
    """This process's CPU time (user + system, s), minor page faults and peak resident memory
    (MiB; Linux's ``ru_maxrss`` is in KiB) since its start."""
    import resource
    r = resource.getrusage(resource.RUSAGE_SELF)
    return {"cpu_s": r.ru_utime + r.ru_stime, "minor_faults": r.ru_minflt, "max_rss_mib": r.ru_maxrss / 1024}


def _key(track: str, speed: float, seed: int) -> str:
    return f"{track}_{speed:g}kmh_seed{seed}"


def _longest_first(points: Sequence[Tuple[str, float, int]], seeds: Sequence[int]) -> List[Tuple[str, float, int]]:
    """The points seed by seed (a study stopped early holds whole sweeps of its first seeds), and
    within a seed the longest runs first: a run's steps are its travel over speed × dt, and the
    travel (the bridge, the gaps and the train) is the same at every speed, so the slowest first
    (ties in the given order). Two workers then end the study on its shortest runs, not one of
    them on a long run while the other waits."""
    rank = {s: i for i, s in enumerate(seeds)}
    order = {p: i for i, p in enumerate(points)}
    return sorted(points, key=lambda p: (rank[p[2]], p[1], order[p]))


def _read_record(f: Path, point: Tuple[str, float, int]) -> Optional[Dict[str, Any]]:
    """A stored run's summary, or None when it is missing or does not read back whole (truncated,
    not JSON, not this point's): such a record is not taken as done."""
    try:
        rec = json.loads(f.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(rec, dict) or "error" in rec:
        return None
    try:
        same = (rec["track"] == point[0] and float(rec["speed_kmh"]) == point[1] and int(rec["seed"]) == point[2])
    except (KeyError, TypeError, ValueError):
        return None
    return rec if same else None


def _manifest(case: Mapping[str, Any], run_kw: Mapping[str, Any]) -> Dict[str, Any]:
    return {"format": _MANIFEST_FORMAT, "case_sha256": output.case_sha256(case),
            "run_options": output._json_safe(dict(sorted(run_kw.items())))}


def _prepare_folder(out: Path, case: Mapping[str, Any], run_kw: Mapping[str, Any], overwrite: bool) -> Path:
    """The study's runs/ folder, after checking that ``out`` holds this study or none: a folder of
    another case or options is an error (``overwrite``: its stored runs are discarded). A folder
    written before the manifest existed (runs/ only) is taken as this study's."""
    runs = out / "runs"
    want = _manifest(case, run_kw)
    mf = out / _MANIFEST
    have = None
    if mf.is_file():
        try:
            have = json.loads(mf.read_text())
        except ValueError:
            have = None
    stored = runs.is_dir() and any(runs.iterdir())
    if overwrite and (stored or have is not None):
        old = out / f".runs.old-{uuid.uuid4().hex[:8]}"
        if runs.exists():
            runs.rename(old)
            shutil.rmtree(old, ignore_errors=True)
        for name in ("study.json", "study.nc", "study_runs.csv", _MANIFEST):
            (out / name).unlink(missing_ok=True)
    elif have is not None and (have.get("case_sha256") != want["case_sha256"]
                               or have.get("run_options") != want["run_options"]):
        what = "case" if have.get("case_sha256") != want["case_sha256"] else \
            f"run options ({have.get('run_options')} there, {want['run_options']} now)"
        raise output.OutputError(f"out: {out} holds a study of another {what}; pass --overwrite "
                                 f"(overwrite=True) to discard it, or choose another folder")
    runs.mkdir(parents=True, exist_ok=True)
    output.atomic_write_json(mf, want)
    return runs


def _progress(total: int, stored: int, enabled: Optional[bool]):
    """The progress bar on stderr: runs done of those to run, failures, elapsed time and ETA.
    ``enabled`` None: only when stderr is a terminal (tqdm's rule)."""
    from tqdm.auto import tqdm
    try:  # a terminal that reports no size (a pty nobody sized) would get no bar at all
        size = os.get_terminal_size(sys.stderr.fileno())
        width = {} if size.columns > 0 and size.lines > 0 else {"ncols": 100, "nrows": 20}
    except (OSError, ValueError, AttributeError):
        width = {}
    return tqdm(total=total, desc=f"tblad study ({stored} stored)" if stored else "tblad study", unit="run",
                file=sys.stderr, disable=None if enabled is None else not enabled,
                dynamic_ncols=not width, postfix={"failed": 0}, **width)


def run_study(case: Any, speeds_kmh: Sequence[float], track_types: Sequence[str],
              seeds: Sequence[int], *, workers: int = 1, scheduler: Optional[str] = None,
              out_dir: Optional[Path] = None, overwrite: bool = False, progress: Optional[bool] = None,
              log=None, **run_kw) -> Dict[str, Any]:
    """Runs every (track, speed, seed) of a case and returns :func:`study_statistics` of them.

    :param case: a case file path, dict or loaded case (tblad.case_study.load_case).
    :param speeds_kmh: train speeds (km/h).
    :param track_types: keys of the case's ``tracks``.
    :param seeds: irregularity seeds (integers ≥ 0); each sets the geometry's and the roughness'.
    :param workers: 1: the runs one after the other in this process; N > 1: a local Dask cluster
        (``distributed.LocalCluster``) of N worker processes with one thread each.
    :param scheduler: address of a running Dask scheduler to run on instead (``workers`` then 1).
    :param out_dir: where each run's summary is stored as it finishes (``runs/``; a stored run is not
        run again) and the study's files are written. None: nothing stored.
    :param overwrite: discard a study stored in ``out_dir`` (else one of the same case and run
        options is resumed and one of another is an error).
    :param progress: the progress bar on stderr: None (default) when stderr is a terminal, False never.
    :param log: a text stream that gets one line per finished run (None: no lines).
    :param run_kw: passed to tblad.case_study.run_case (contact, dt_s, n_cars, modes, …).
    :returns: the statistics (:func:`study_statistics`) with ``provenance``.
    """
    from . import case_study as cs
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
        raise ValueError(f"workers: must be an integer >= 1, got {workers!r}")
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()):
        raise ValueError(f"scheduler: must be a Dask scheduler address (tcp://host:port), got {scheduler!r}")
    if scheduler is not None and workers != 1:
        raise ValueError(f"workers: the scheduler at {scheduler} has its own workers; give workers (a local "
                         f"cluster) or scheduler, not both (got workers={workers})")
    seeds = [int(s) for s in seeds]
    if not seeds or any(s < 0 for s in seeds):
        raise ValueError(f"seeds: must be one or more integers >= 0, got {seeds!r}")
    speeds = [float(v) for v in speeds_kmh]
    if not speeds or any(not (v > 0 and np.isfinite(v)) for v in speeds):
        raise ValueError(f"speeds_kmh: must be one or more finite speeds > 0, got {list(speeds_kmh)!r}")
    tracks = list(track_types)
    c = case if isinstance(case, Mapping) and case.get("_loaded") else cs.load_case(case)
    for tt in tracks:
        if tt not in c["tracks"]:
            raise ValueError(f"tracks: {tt!r} is not one of {sorted(c['tracks'])}")
    runs_dir = None
    if out_dir is not None:
        out_dir = output.check_output_folder(out_dir, inputs=output.case_input_files(case), resume=True,
                                             kind="study")
        runs_dir = _prepare_folder(out_dir, c, run_kw, overwrite)
    # seed by seed, so that a study stopped early holds whole sweeps of its first seeds
    points = [(tt, v, s) for s in seeds for v in speeds for tt in tracks]
    results: Dict[str, Any] = {}
    todo = []
    for p in points:
        rec = _read_record(runs_dir / (_key(*p) + ".json"), p) if runs_dir is not None else None
        if rec is not None:
            results[_key(*p)] = rec
        else:
            todo.append(p)
    n_stored = len(points) - len(todo)
    todo = _longest_first(todo, seeds)
    # the name of this study for the per-process model cache: a new study never gets an earlier one's
    scope = f"study-{uuid.uuid4().hex}"
    t0 = time.perf_counter()
    done = 0
    bar = _progress(len(todo), n_stored, progress)

    def finished(p, status: str, value: Any) -> None:
        nonlocal done
        done += 1
        k = _key(*p)
        if status == "error":
            results[k] = {"error": value["message"], "error_type": value.get("type"),
                          "traceback": value.get("traceback"), "track": p[0], "speed_kmh": p[1], "seed": p[2]}
            if runs_dir is not None:
                output.atomic_write_json(runs_dir / (k + ".error.json"), results[k], indent=1)
        else:
            results[k] = value
            if runs_dir is not None:
                output.atomic_write_json(runs_dir / (k + ".json"), value, indent=1)
                (runs_dir / (k + ".error.json")).unlink(missing_ok=True)  # an earlier failure, now done
        fails = sum(1 for r in results.values() if "error" in r)
        bar.set_postfix(failed=fails, refresh=False)
        bar.update(1)
        if log is not None:
            el = time.perf_counter() - t0
            eta = el / done * (len(todo) - done)
            print(f"tblad sweep: {done}/{len(todo)} runs ({n_stored} stored before), "
                  f"{fails} failed, {k} {'FAILED: ' + value['message'] if status == 'error' else 'done'}, "
                  f"elapsed {el:.0f} s, ETA {eta:.0f} s", file=log, flush=True)

    cache = {"builds": 0, "hits": 0}
    try:
        if todo and (workers > 1 or scheduler is not None):
            cache = _run_dask(c, todo, run_kw, finished, workers=workers, scheduler=scheduler, scope=scope)
        else:
            for p in todo:
                finished(p, *_run_one_safe(c, p[0], p[1], p[2], run_kw, scope))
            cache = _cache_counts(scope)
    finally:
        bar.close()
        from . import model_cache
        if model_cache.stats()["scope"] == scope:  # the serial path's models: not kept past the study
            model_cache.clear()
    st = study_statistics(results, speeds, tracks, seeds)
    st["provenance"] = output.provenance(
        c, dict(run_kw, speeds_kmh=speeds, tracks=tracks, seeds=seeds),
        workers=workers, scheduler=scheduler, runs=len(points), runs_stored_before=n_stored,
        runs_failed=len(st["failed"]), wall_s=time.perf_counter() - t0,
        model_cache={"bridge_and_track_builds": cache["builds"], "served_from_cache": cache["hits"]},
        **({"dask": cache["timings"]} if "timings" in cache else {}))
    if out_dir is not None:
        write_study(st, out_dir, results)
    return st


#: The modules a run imports (tblad.case_study's builders, the schema, the post-processing): the
#: local cluster's fork server imports them once, so that its workers start with them imported
#: (tests/python/test_study_dask.py checks that a run imports no tblad module beyond these).
WORKER_MODULES = ("tblad.study", "tblad.case_study", "tblad.schema", "tblad.bridge", "tblad.track",
                  "tblad.vehicle", "tblad.irregularity", "tblad.levels", "tblad.evaluation")

#: The local cluster's Dask settings, set (``dask.config.set``) while it starts; its Nanny reads
#: them then and passes them to its worker. The keys and their defaults are distributed's
#: configuration reference (https://docs.dask.org/en/stable/configuration.html, the file
#: distributed/distributed.yaml). What each saves was measured (bench/README.md); none
#: changes a number (tests/python/test_study_dask.py compares the runs with the serial ones).
LOCAL_CLUSTER_CONFIG = {
    # distributed's Nanny sets MALLOC_TRIM_THRESHOLD_=65536 in the environment of every worker
    # it starts (the distributed.nanny.pre-spawn-environ setting, so that a worker gives freed
    # memory back to the system; https://distributed.dask.org/en/stable/worker-memory.html). Set,
    # it turns glibc's dynamic trim threshold off and fixes it at 64 KiB (glibc manual, "Malloc
    # Tunable Parameters": https://www.gnu.org/software/libc/manual/html_node/Malloc-Tunable-Parameters.html),
    # and a run, which frees and allocates blocks above that size many times, then returns the
    # pages and faults them back in: about 160 000 more page faults and 1.4 times the CPU time of
    # the same run without it (measured, bench/README.md). None removes the key (distributed drops
    # a pre-spawn variable whose value is None), so a worker allocates as the serial process does.
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
    # the worker's statistical profiler samples the running task's stack every 10 ms
    # (distributed.worker.profile.interval) for the dashboard's profile plot; a study does not
    # read it, and it costs each worker 1-2 % of a core
    "distributed.worker.profile.enabled": False,
    # the event loops' health check (every 20 ms), the memory monitors of each worker and its
    # nanny (every 100 ms: a run's memory is steady, a few hundred MiB) and the system monitor
    # (every 500 ms, the dashboard's CPU and memory plots) wake the idle cluster's three processes
    # up: 3.3 % of a core in all, 0.9 % at these intervals (measured on an idle cluster)
    "distributed.admin.tick.interval": "500ms",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
    # the workers forked from one fork server (multiprocessing's "forkserver" start method,
    # https://docs.python.org/3/library/multiprocessing.html#contexts-and-start-methods) that has
    # imported WORKER_MODULES, instead of each spawned interpreter importing distributed, then
    # tblad, numpy and scipy at its first run; a forked worker also exits without the
    # interpreter's teardown. The fork server is single-threaded (a fork of this process, whose
    # event-loop threads and the core's OpenMP runtime would be copied mid-state, is not safe).
    "distributed.worker.multiprocessing-method": "forkserver",
}


def _local_cluster(workers: int):
    """A ``distributed.LocalCluster`` of ``workers`` processes with one thread each, started with
    :data:`LOCAL_CLUSTER_CONFIG` (spawned workers where the platform has no fork server)."""
    import multiprocessing

    import dask
    from distributed import LocalCluster
    cfg = dict(LOCAL_CLUSTER_CONFIG)
    forkserver = "forkserver" in multiprocessing.get_all_start_methods()
    if not forkserver:
        cfg.pop("distributed.worker.multiprocessing-method")
    with _without_dasks_trim(), dask.config.set(cfg):
        if forkserver:
            from distributed.utils import get_mp_context
            # distributed sets the fork server's modules at its first call (its own packages,
            # once per process); these replace them before the server starts. A fork server
            # already running (an earlier study of this process) keeps what it imported.
            get_mp_context().set_forkserver_preload(["distributed", *WORKER_MODULES])
        # processes (the core releases the GIL, but each run holds its own large model), one thread
        # each: a run is single-threaded, more threads would only contend for the cores
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                            dashboard_address=":0", silence_logs=logging.ERROR)


@contextlib.contextmanager
def _without_dasks_trim() -> Iterator[None]:
    """This process's MALLOC_TRIM_THRESHOLD_ left out of its environment while the block runs, when
    it is the value of distributed's pre-spawn environment. A Nanny of distributed's defaults
    started earlier in this process (a cluster of the caller's own) wrote that environment into
    this process's (the Nanny's docstring: "even if this means poisoning the process running the
    Nanny"), and the fork server or a spawned worker started now would inherit it; any other value
    is the caller's own and is kept."""
    import dask
    key = "MALLOC_TRIM_THRESHOLD_"
    dasks = dask.config.get("distributed.nanny.pre-spawn-environ", {}).get(key)
    left_out = os.environ.pop(key) if dasks is not None and os.environ.get(key) == str(dasks) else None
    try:
        yield
    finally:
        if left_out is not None:
            os.environ[key] = left_out


def _local_cluster_while(workers: int, run_here: Optional[Callable[[], None]],
                         then: Callable[[Any], Any] = lambda cluster: None) -> Tuple[Any, float, Any]:
    """:func:`_local_cluster`, started in a thread which then calls ``then(cluster)`` (the client's
    connection and the runs' submission), while ``run_here()`` (None: nothing) runs in this one.
    Returns the cluster, how long its start took (s) and what ``then`` returned (a tuple whose first
    item, when it has one, is the client). The start is mostly its fork server's imports, on one
    core: the other is free for a run meanwhile, and the workers get theirs as soon as they are up.
    On an interruption of ``run_here`` the client and the cluster, once up, are closed before the
    interruption goes on."""
    from concurrent.futures import ThreadPoolExecutor

    def start() -> Tuple[Any, float, Any]:
        t0 = time.perf_counter()
        cluster = _local_cluster(workers)
        up = time.perf_counter() - t0
        try:
            return cluster, up, then(cluster)
        except BaseException:
            cluster.close()
            raise
    pool = ThreadPoolExecutor(1, thread_name_prefix="tblad-cluster-start")
    starting = pool.submit(start)
    pool.shutdown(wait=False)
    try:
        if run_here is not None:
            run_here()
    except BaseException:
        with contextlib.suppress(Exception):
            cluster, _, got = starting.result()
            if isinstance(got, tuple) and got:
                got[0].close()
            cluster.close()
        raise
    return starting.result()


def _run_dask(case: Mapping[str, Any], todo: List[Tuple[str, float, int]], run_kw: Mapping[str, Any],
              finished, *, workers: int, scheduler: Optional[str], scope: str) -> Dict[str, Any]:
    """Runs ``todo`` on Dask (a local cluster of ``workers`` processes, or the ``scheduler``) and
    calls ``finished(point, status, value)`` in this process as each run completes. The runs are
    handed out in ``todo``'s order (each a priority one below the one before, so the scheduler's
    queue keeps it), and each worker keeps the study's bridge and track models (``scope``). A local
    cluster starts while this process runs ``todo``'s first run (as the serial path does, its
    models in this process's cache; where a study has more than one run to do); the others are
    handed out as soon as the cluster is up.
    Returns the model-cache builds and hits, summed over the workers and this process, and
    ``timings``: ``runs_here`` (the runs done in this process, 0 or 1) and where the wall time
    went (s): ``cluster_start_s`` (the local cluster's own start), ``start_s`` (until the runs were
    handed out: the cluster's start and the client's connection), ``runs_s`` (from then to the
    last result), ``tail_s`` (the last result after the one before it: about how long one worker
    ran alone at the end), ``close_s`` (the client's and the cluster's shutdown), and from the
    workers' start the CPU time (``worker_cpu_s``, user + system) and minor page faults
    (``worker_minor_faults``) summed over them, and the largest peak resident memory
    (``worker_max_rss_mib``, MiB); a running scheduler's workers count from their own start,
    earlier work included."""
    from distributed import Client, as_completed

    t0 = time.perf_counter()
    here = scheduler is None and len(todo) > 1
    timings: Dict[str, Any] = {"runs_here": int(here)}
    sent = todo[1:] if here else todo

    def connect(target: Any) -> Tuple[Any, List[Any], Dict[str, Tuple[str, float, int]], float]:
        try:
            client = Client(target)
        except OSError as e:  # no scheduler there (the connection timed out or was refused)
            raise ValueError(f"scheduler: no Dask scheduler answered at {scheduler!r}: {e}") from e
        try:
            timings["start_s"] = time.perf_counter() - t0
            shared = client.scatter(dict(case), broadcast=True)  # sent once, not with every task
            tag = uuid.uuid4().hex[:8]
            futures, point = [], {}
            for i, p in enumerate(sent):
                fu = client.submit(_run_one_safe, shared, p[0], p[1], p[2], dict(run_kw), scope,
                                   key=f"tblad-run-{_key(*p)}-{tag}", pure=False, priority=len(sent) - i)
                futures.append(fu)
                point[fu.key] = p
        except BaseException:
            client.close()
            raise
        return client, futures, point, time.perf_counter()

    mine = {"builds": 0, "hits": 0}  # this process's model-cache counts of its run

    def first_here() -> None:
        p = todo[0]
        finished(p, *_run_one_safe(case, p[0], p[1], p[2], run_kw, scope))
        mine.update(_cache_counts(scope, release=True))  # its models are not needed here again

    cluster = client = None
    try:
        if scheduler is None:
            try:
                cluster, timings["cluster_start_s"], (client, futures, point, t_submit) = \
                    _local_cluster_while(workers, first_here if here else None, connect)
            except RuntimeError as e:
                # the usual cause: the worker processes start by importing the calling script, which
                # then starts a study of its own instead of serving as a worker
                raise RuntimeError(f"workers: the local Dask cluster's {workers} worker processes did "
                                   f"not start ({e}); a script that calls run_study(workers > 1) must do "
                                   f"so under `if __name__ == \"__main__\":`") from e
        else:
            client, futures, point, t_submit = connect(scheduler)
        arrived = []
        for fu in as_completed(futures):
            p = point[fu.key]
            try:
                status, value = fu.result()
            except Exception as e:  # noqa: BLE001 — the worker died (KilledWorker) or the task was lost
                status, value = "error", {"message": f"{type(e).__name__}: {e}", "type": type(e).__name__}
            arrived.append(time.perf_counter())
            finished(p, status, value)
        timings["runs_s"] = arrived[-1] - t_submit
        timings["tail_s"] = arrived[-1] - arrived[-2] if len(arrived) > 1 else 0.0
        try:
            per_worker = client.run(_cache_counts, scope, True)
            use = client.run(_process_usage)
            timings["worker_cpu_s"] = sum(u["cpu_s"] for u in use.values())
            timings["worker_minor_faults"] = sum(u["minor_faults"] for u in use.values())
            timings["worker_max_rss_mib"] = max(u["max_rss_mib"] for u in use.values())
        except Exception:  # noqa: BLE001 — a worker gone at the end: the counts are only a report
            per_worker = {}
        out: Dict[str, Any] = {k: mine[k] + sum(c[k] for c in per_worker.values()) for k in ("builds", "hits")}
        out["timings"] = timings
        return out
    finally:
        t_close = time.perf_counter()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
        timings["close_s"] = time.perf_counter() - t_close


def _stats(values: Sequence[float]) -> Dict[str, Optional[float]]:
    a = np.asarray([v for v in values if v is not None and np.isfinite(v)], float)
    if a.size == 0:
        return {"n": 0, "mean": None, "std": None, "min": None, "max": None, "q95": None}
    return {"n": int(a.size), "mean": float(a.mean()), "std": float(a.std(ddof=1)) if a.size > 1 else 0.0,
            "min": float(a.min()), "max": float(a.max()), "q95": float(np.quantile(a, 0.95))}


def _level(summary: Mapping[str, Any], probe: str, metric: str) -> Optional[float]:
    lv = summary.get("levels", {}).get(probe)
    return None if lv is None else lv.get(metric)


def study_statistics(results: Mapping[str, Any], speeds_kmh: List[float], tracks: List[str],
                     seeds: List[int]) -> Dict[str, Any]:
    """Statistics over seeds per (track, speed) of every scalar summary number, of the level
    differences slab − ladder (deck) and sleeper − deck (ladder) per seed, and of the deck and
    sleeper 1/3-octave spectra (max over 1 s segments)."""
    out: Dict[str, Any] = {"speeds_kmh": speeds_kmh, "tracks": tracks, "seeds": seeds,
                           "failed": [r for r in results.values() if "error" in r], "points": {},
                           "spectra": {}, "differences": {}}
    for tt in tracks:
        pts = []
        for v in speeds_kmh:
            runs = [results.get(_key(tt, v, s)) for s in seeds]
            runs = [r for r in runs if r is not None and "error" not in r]
            keys = sorted({k for r in runs for k, x in r.items()
                           if isinstance(x, (int, float)) and not isinstance(x, bool)})
            p = {"speed_kmh": v, "runs": len(runs),
                 "stats": {k: _stats([r.get(k) for r in runs]) for k in keys if k != "seed"}}
            for probe in (_DECK, _SLEEPER):
                for m in LEVEL_METRICS:
                    vals = [_level(r, probe, m) for r in runs]
                    if any(x is not None for x in vals):
                        p["stats"][f"levels.{probe}.{m}"] = _stats(vals)
            pts.append(p)
            for probe in (_DECK, _SLEEPER):
                spec = [r["levels"][probe]["third_octave"] for r in runs if probe in r.get("levels", {})]
                if spec:
                    arr = np.array([[np.nan if x is None else x for x in s["max_1s_db"]] for s in spec], float)
                    out["spectra"].setdefault(tt, {}).setdefault(probe, []).append({
                        "speed_kmh": v, "nominal_hz": spec[0]["nominal_hz"],
                        "mean_db": [float(x) for x in np.nanmean(arr, axis=0)],
                        "std_db": [float(x) for x in (np.nanstd(arr, axis=0, ddof=1) if len(arr) > 1 else 0 * arr[0])]})
        out["points"][tt] = pts
    # differences per seed, then statistics
    diffs: Dict[str, Any] = {}
    for m in LEVEL_METRICS + ("deck_level_db",):
        if "ladder" in tracks and "slab" in tracks:
            rows = []
            for v in speeds_kmh:
                d = []
                for s in seeds:
                    a, b = results.get(_key("slab", v, s)), results.get(_key("ladder", v, s))
                    if a and b and "error" not in a and "error" not in b:
                        x = a.get(m) if m == "deck_level_db" else _level(a, _DECK, m)
                        y = b.get(m) if m == "deck_level_db" else _level(b, _DECK, m)
                        if x is not None and y is not None:
                            d.append(x - y)
                rows.append(_stats(d))
            diffs[f"slab_minus_ladder.deck.{m}"] = rows
        if "ladder" in tracks:
            rows = []
            for v in speeds_kmh:
                d = []
                for s in seeds:
                    b = results.get(_key("ladder", v, s))
                    if b and "error" not in b:
                        x, y = _level(b, _SLEEPER, m if m != "deck_level_db" else "overall_max_1s_db"), \
                            _level(b, _DECK, m if m != "deck_level_db" else "overall_max_1s_db")
                        if x is not None and y is not None:
                            d.append(x - y)
                rows.append(_stats(d))
            diffs[f"sleeper_minus_deck.ladder.{m}"] = rows
    out["differences"] = diffs
    return out


def mean_sweep(study: Mapping[str, Any]) -> Dict[str, Any]:
    """The study in the sweep format of tblad.case_plots.plot_sweep and tblad.report: per track a
    list (per speed) of the seeds' mean of every scalar summary number."""
    out: Dict[str, Any] = {"speeds_kmh": study["speeds_kmh"]}
    for tt, pts in study["points"].items():
        out[tt] = [{k: st["mean"] for k, st in p["stats"].items()} for p in pts]
    return out


def _per_run_values(results: Mapping[str, Any]) -> Dict[str, Dict[str, Any]]:
    """Per run key: its scalar numbers (summary keys and ``levels.<probe>.<metric>``)."""
    out = {}
    for k, r in results.items():
        if "error" in r:
            continue
        vals = {n: float(x) for n, x in r.items()
                if isinstance(x, (int, float)) and not isinstance(x, bool) and n != "seed"}
        for probe in (_DECK, _SLEEPER):
            for m in LEVEL_METRICS:
                x = _level(r, probe, m)
                if isinstance(x, (int, float)) and not isinstance(x, bool):
                    vals[f"levels.{probe}.{m}"] = float(x)
        out[k] = vals
    return out


def study_dataset(study: Mapping[str, Any], results: Mapping[str, Any]):
    """The study as an ``xarray.Dataset``: every scalar number per run on (track, speed, seed) (NaN
    where a run failed or lacks it; ``failed`` true there), its statistics over the seeds as
    ``<name>_stats`` on (track, speed, statistic), the level differences' statistics as
    ``<difference>_stats`` on (speed, statistic), the mean and standard deviation of the 1/3-octave
    spectra on (track, probe, speed, band_hz), and the provenance as global attributes."""
    import xarray as xr

    from . import results_io
    tracks, speeds, seeds = list(study["tracks"]), list(study["speeds_kmh"]), list(study["seeds"])
    shape = (len(tracks), len(speeds), len(seeds))
    per = _per_run_values(results)
    names = sorted({n for v in per.values() for n in v})
    failed = np.zeros(shape, bool)
    error = np.full(shape, "", dtype=object)
    arrays = {n: np.full(shape, np.nan) for n in names}
    for i, tt in enumerate(tracks):
        for j, v in enumerate(speeds):
            for k, sd in enumerate(seeds):
                key = _key(tt, v, sd)
                r = results.get(key)
                if r is not None and "error" in r:
                    failed[i, j, k] = True
                    error[i, j, k] = str(r["error"])
                for n, x in per.get(key, {}).items():
                    arrays[n][i, j, k] = x
    run_dims = ("track", "speed", "seed")
    data = {"failed": (run_dims, failed, {"description": "true where the run failed (its error in 'error')"}),
            "error": (run_dims, error, {"description": "the failed run's error message ('' where it ran)"})}
    for n, a in arrays.items():
        data[n] = (run_dims, a, {"units": _unit_of(n), "description": f"{n} of each run (summary.json)"})
    stat_names = sorted({n for pts in study["points"].values() for p in pts for n in p["stats"]})
    for n in stat_names:
        a = np.full((len(tracks), len(speeds), len(STATISTICS)), np.nan)
        for i, tt in enumerate(tracks):
            for j, p in enumerate(study["points"].get(tt, [])):
                st = p["stats"].get(n)
                if st:
                    a[i, j] = [np.nan if st[q] is None else st[q] for q in STATISTICS]
        data[f"{n}_stats"] = (("track", "speed", "statistic"), a,
                              {"units": _unit_of(n), "description": f"statistics of {n} over the seeds "
                               "(n, mean, sample standard deviation, min, max, 95 % quantile)"})
    for n, rows in study.get("differences", {}).items():
        a = np.array([[np.nan if r[q] is None else r[q] for q in STATISTICS] for r in rows], float)
        data[f"{n}_stats"] = (("speed", "statistic"), a,
                              {"units": "dB", "description": f"{n}: the difference per seed, then its "
                               "statistics over the seeds"})
    coords = {"track": ("track", np.array(tracks, dtype=object)),
              "speed": ("speed", np.asarray(speeds, float), {"units": "km/h", "description": "train speed"}),
              "seed": ("seed", np.asarray(seeds, int), {"description": "irregularity seed"}),
              "statistic": ("statistic", np.array(STATISTICS, dtype=object),
                            {"description": "n: runs; std with ddof = 1; q95: 95 % quantile (numpy, linear)"})}
    spectra = study.get("spectra", {})
    probes = sorted({pr for t in spectra.values() for pr in t})
    bands = next((rows[0]["nominal_hz"] for t in spectra.values() for rows in t.values() if rows), None)
    if probes and bands:
        mean = np.full((len(tracks), len(probes), len(speeds), len(bands)), np.nan)
        std = np.full_like(mean, np.nan)
        for i, tt in enumerate(tracks):
            for q, pr in enumerate(probes):
                for row in spectra.get(tt, {}).get(pr, []):
                    j = speeds.index(row["speed_kmh"])
                    mean[i, q, j] = row["mean_db"]
                    std[i, q, j] = row["std_db"]
        dims = ("track", "probe", "speed", "band_hz")
        data["spectrum_mean_db"] = (dims, mean, {"units": "dB", "description": "1/3-octave band level, max over "
                                                 "1 s segments (re 1e-6 m/s^2), mean over the seeds"})
        data["spectrum_std_db"] = (dims, std, {"units": "dB", "description": "its standard deviation over the seeds"})
        coords["probe"] = ("probe", np.array(probes, dtype=object))
        coords["band_hz"] = ("band_hz", np.asarray(bands, float), {"units": "Hz", "description": "nominal band centre"})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs["title"] = "tblad study: speeds x track types x irregularity seeds"
    prov = study.get("provenance") or {}
    ds.attrs.update(results_io.provenance_attrs(prov))
    return ds


def _unit_of(name: str) -> str:
    """The unit a summary key names (every key carries it: ``_mm``, ``_ms2``, ``_db``, …)."""
    for suffix, unit in (("_mm", "mm"), ("_ms2", "m/s^2"), ("_db", "dB"), ("_kn", "kN"), ("_kmh", "km/h"),
                         ("_s", "s"), ("_n", "N"), ("_m", "m"), ("_hz", "Hz")):
        if name.endswith(suffix):
            return unit
    return "1"


def write_study(study: Mapping[str, Any], out_dir: Path, results: Mapping[str, Any]) -> None:
    """Writes study.json, study.nc and study_runs.csv into ``out_dir``, each atomically."""
    import csv
    import io

    from . import results_io
    out_dir = Path(out_dir)
    output.atomic_write_json(out_dir / "study.json", study, indent=1)
    ds = study_dataset(study, results)
    with output.atomic_path(out_dir / "study.nc") as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")
    rows = []
    for tt in study["tracks"]:
        for v in study["speeds_kmh"]:
            for sd in study["seeds"]:
                r = results.get(_key(tt, v, sd))
                if r is None:
                    continue
                flat = results_io._flat_scalars({k: x for k, x in r.items()
                                                 if k not in ("provenance", "traceback")})
                rows.append(dict({"track": tt, "speed_kmh": v, "seed": sd,
                                  "status": "failed" if "error" in r else "done"}, **flat))
    cols: List[str] = []
    for row in rows:
        cols += [c for c in row if c not in cols]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n", restval="")
    w.writeheader()
    w.writerows(rows)
    output.atomic_write_text(out_dir / "study_runs.csv", buf.getvalue())


def plot_study(study: Mapping[str, Any], out: Path) -> List[Path]:
    """Figures with the spread over seeds (mean ± standard deviation): the deck level per track,
    the slab − ladder and sleeper − deck differences, and the 1/3-octave spectra (deck, sleeper)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    v = np.asarray(study["speeds_kmh"], float)
    n_seeds = len(study["seeds"])
    paths = []

    def ms(rows):
        m = np.array([np.nan if r["mean"] is None else r["mean"] for r in rows], float)
        s = np.array([np.nan if r["std"] is None else r["std"] for r in rows], float)
        return m, s

    f, axs = plt.subplots(1, 3, figsize=(16, 4.2))
    for tt, pts in study["points"].items():
        rows = [p["stats"].get("deck_level_db", {"mean": None, "std": None}) for p in pts]
        m, s = ms(rows)
        axs[0].errorbar(v, m, yerr=s, marker="o", capsize=3, label=f"{tt} track")
    axs[0].set_ylabel("deck level 1–200 Hz, max 1 s (dB re 1e-6 m/s²)")
    d = study["differences"]
    if "slab_minus_ladder.deck.deck_level_db" in d:
        for m_name, style in (("overall_max_1s_db", "o-"), ("vlz_max_1s_db", "s--"), ("max_band_1s_db", "^:")):
            m, s = ms(d[f"slab_minus_ladder.deck.{m_name}"])
            axs[1].errorbar(v, m, yerr=s, fmt=style, capsize=3, label=m_name)
        axs[1].axhspan(6, 10, color="0.85", label="paper 6–10 dB")
        axs[1].set_ylabel("deck level, slab − ladder (dB)")
    if "sleeper_minus_deck.ladder.overall_max_1s_db" in d:
        for m_name, style in (("overall_max_1s_db", "o-"), ("vlz_max_1s_db", "s--")):
            m, s = ms(d[f"sleeper_minus_deck.ladder.{m_name}"])
            axs[2].errorbar(v, m, yerr=s, fmt=style, capsize=3, label=m_name)
        axs[2].axhspan(25, 35, color="0.85", label="paper 25–35 dB (40–80 km/h)")
        axs[2].set_ylabel("ladder: sleeper − deck level (dB)")
    for ax in axs:
        ax.set_xlabel("train speed (km/h)")
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:  # a panel without data (one track only) has no legend
            ax.legend(fontsize=8)
    f.suptitle(f"side span mid-span, mean ± std over {n_seeds} irregularity seed(s)")
    f.tight_layout()
    p = out / "levels_over_seeds.png"
    with output.atomic_path(p) as tmp:
        f.savefig(tmp, dpi=120)
    plt.close(f)
    paths.append(p)
    # 1/3-octave spectra at the speed nearest 80 km/h
    spectra = study.get("spectra", {})
    if spectra:
        i80 = int(np.argmin(np.abs(v - 80.0)))
        f, ax = plt.subplots(figsize=(7.5, 4.5))
        for tt, probes in spectra.items():
            for probe, rows in probes.items():
                r = rows[i80]
                fc = np.asarray(r["nominal_hz"], float)
                m, s = np.asarray(r["mean_db"]), np.asarray(r["std_db"])
                lbl = f"{tt}, {'deck' if probe.startswith('deck') else 'sleeper'}"
                ax.semilogx(fc, m, "o-" if probe.startswith("deck") else "s--", label=lbl)
                ax.fill_between(fc, m - s, m + s, alpha=0.2)
        ax.set_xlabel("1/3-octave band centre (Hz)")
        ax.set_ylabel("band level, max over 1 s (dB re 1e-6 m/s²)")
        ax.set_title(f"side span mid-span, {v[i80]:g} km/h, mean ± std over {n_seeds} seed(s)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        f.tight_layout()
        p = out / "third_octave_spectra.png"
        with output.atomic_path(p) as tmp:
            f.savefig(tmp, dpi=120)
        plt.close(f)
        paths.append(p)
    return paths

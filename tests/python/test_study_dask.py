"""Studies on Dask distributed (tblad.study): a real LocalCluster of 2 worker processes gives the
same numbers as the serial run; a failed run is recorded and the others go on; an interrupted
study completes only what is missing; study.nc holds the per-run values and the statistics.

The earlier variant of the case with one car (~3 s a run) at one speed and two seeds, plus a
track whose definition is broken (its runs fail at once, in the worker) — 2 real runs per study.
"""
import contextlib
import copy
import io
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from tblad import case_study as cs
from tblad import output, study

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "examples" / "paper_ladder_tbt3352.json"
SPEEDS, SEEDS = [100.0], [1, 2]
KW = dict(n_cars=1)
# numbers that are not results of the model: the wall-clock times and the provenance
_NOT_RESULTS = {"wall_s", "loop_wall_s", "setup_wall_s", "provenance"}


def _case():
    c = cs.load_case(CASE)
    bad = copy.deepcopy(c["tracks"]["ladder"])
    # a rail element longer than half a fastener bay: the case's schema accepts it (a positive
    # length), the track's builder refuses it, so its runs fail in the worker, at once
    bad["rail"] = dict(bad.get("rail", {}), element_length_m=100.0)
    c["tracks"]["broken"] = bad
    return cs.load_case(c)


def _results(record):
    return {k: v for k, v in record.items() if k not in _NOT_RESULTS}


def _records(out):
    return {p.name: json.loads(p.read_text()) for p in sorted((out / "runs").iterdir())}


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    log = io.StringIO()
    st = study.run_study(_case(), SPEEDS, ["ladder", "broken"], SEEDS, out_dir=out, log=log, **KW)
    return out, st, log.getvalue()


@pytest.fixture(scope="module")
def dask2(tmp_path_factory):
    out = tmp_path_factory.mktemp("dask")
    log = io.StringIO()
    st = study.run_study(_case(), SPEEDS, ["ladder", "broken"], SEEDS, workers=2, out_dir=out, log=log, **KW)
    return out, st, log.getvalue()


@pytest.mark.slow
def test_two_dask_workers_give_the_serial_numbers(serial, dask2):
    (so, ss, _), (do, ds, dlog) = serial, dask2
    assert "4/4 runs" in dlog
    sr, dr = _records(so), _records(do)
    assert sorted(sr) == sorted(dr) == ["broken_100kmh_seed1.error.json", "broken_100kmh_seed2.error.json",
                                        "ladder_100kmh_seed1.json", "ladder_100kmh_seed2.json"]
    for name in ("ladder_100kmh_seed1.json", "ladder_100kmh_seed2.json"):
        assert _results(sr[name]) == _results(dr[name])  # identical, not close
    assert sr["ladder_100kmh_seed1.json"]["deck_level_db"] != sr["ladder_100kmh_seed2.json"]["deck_level_db"]
    # the statistics too, but for the wall times
    pts = lambda st: {k: v for k, v in st["points"]["ladder"][0]["stats"].items() if "wall" not in k}  # noqa: E731
    assert pts(ss) == pts(ds) and ss["spectra"] == ds["spectra"]
    assert ds["provenance"]["workers"] == 2 and ss["provenance"]["workers"] == 1
    # the per-process model cache. Every run asks for the bridge (4 requests) and the ladder's runs
    # for the ladder's model (2; the broken track's build fails and is not cached). The serial
    # process builds each once (2 builds, 4 served). On Dask the first run (ladder, seed 1) goes in
    # this process while the cluster starts (2 builds); the workers run the other three, each
    # building the bridge at its first run and the ladder's model at the ladder's run: 2 or 3
    # builds over the 2 workers, 4 or 5 in all, of 6 requests
    sc, dc = ss["provenance"]["model_cache"], ds["provenance"]["model_cache"]
    assert sc == {"bridge_and_track_builds": 2, "served_from_cache": 4}
    assert ds["provenance"]["dask"]["runs_here"] == 1
    assert 4 <= dc["bridge_and_track_builds"] <= 5
    assert dc["bridge_and_track_builds"] + dc["served_from_cache"] == 6


@pytest.mark.slow
def test_a_failed_run_is_recorded_and_the_others_go_on(dask2):
    out, st, log = dask2
    assert len(st["failed"]) == 2 and {f["track"] for f in st["failed"]} == {"broken"}
    err = json.loads((out / "runs" / "broken_100kmh_seed1.error.json").read_text())
    assert "tracks.broken.rail.element_length_m" in err["error"] and err["seed"] == 1
    assert "2 failed" in log and st["points"]["ladder"][0]["runs"] == 2


@pytest.mark.slow
def test_study_nc_holds_the_runs_and_the_statistics(dask2):
    out, st, _ = dask2
    with xr.open_dataset(out / "study.nc", engine="h5netcdf") as ds:
        assert dict(ds.sizes) == {"track": 2, "speed": 1, "seed": 2, "statistic": 6, "probe": 2, "band_hz": 24}
        assert list(ds.track.values) == ["ladder", "broken"] and list(ds.seed.values) == SEEDS
        runs = _records(out)
        for k, s in enumerate(SEEDS):
            rec = runs[f"ladder_100kmh_seed{s}.json"]
            v = ds["deck_level_db"].sel(track="ladder", speed=100.0, seed=s)
            assert float(v) == rec["deck_level_db"]
            assert float(ds["levels.deck.vertical.span1.vlz_max_1s_db"].sel(track="ladder", speed=100.0, seed=s)) == \
                rec["levels"]["deck.vertical.span1"]["vlz_max_1s_db"]
        assert bool(ds.failed.sel(track="broken").all()) and not bool(ds.failed.sel(track="ladder").any())
        assert np.isnan(ds["deck_level_db"].sel(track="broken")).all()
        stats = ds["deck_level_db_stats"].sel(track="ladder", speed=100.0)
        ref = st["points"]["ladder"][0]["stats"]["deck_level_db"]
        for q in study.STATISTICS:
            assert float(stats.sel(statistic=q)) == ref[q]
        # mean and sample standard deviation over the seeds, from the per-run values
        vals = ds["deck_level_db"].sel(track="ladder", speed=100.0).values
        assert float(stats.sel(statistic="mean")) == pytest.approx(vals.mean(), rel=1e-12)
        assert float(stats.sel(statistic="std")) == pytest.approx(vals.std(ddof=1), rel=1e-12)
        assert ds["deck_level_db"].attrs["units"] == "dB"
        assert ds.attrs["case_sha256"] == output.case_sha256(_case())
    assert json.loads((out / "study.json").read_text())["provenance"]["seeds"]
    assert (out / "study_runs.csv").read_text().count("\n") == 5  # header + 4 runs


@pytest.mark.slow
def test_an_interrupted_study_completes_only_what_is_missing(serial, tmp_path):
    src, st, _ = serial
    out = tmp_path / "resumed"
    shutil.copytree(src, out)
    runs = out / "runs"
    # seed 2's record half written (a writer killed without the rename), seed 1's in the format of
    # the code before provenance and the manifest existed
    (runs / "ladder_100kmh_seed2.json").write_text('{"speed_kmh": 100.0, "track": "ladder", "deck_le')
    old = json.loads((runs / "ladder_100kmh_seed1.json").read_text())
    old.pop("provenance")
    (runs / "ladder_100kmh_seed1.json").write_text(json.dumps(old, indent=1))
    (out / "study_manifest.json").unlink()
    log = io.StringIO()
    st2 = study.run_study(_case(), SPEEDS, ["ladder"], SEEDS, out_dir=out, log=log, **KW)
    assert "1/1 runs (1 stored before)" in log.getvalue()
    redone = json.loads((runs / "ladder_100kmh_seed2.json").read_text())
    assert _results(redone) == _results(_records(src)["ladder_100kmh_seed2.json"])
    a = st["points"]["ladder"][0]["stats"]["deck_level_db"]
    assert st2["points"]["ladder"][0]["stats"]["deck_level_db"] == a
    # a record that is whole but not this point's (a renamed file) is not taken as done either
    (runs / "ladder_100kmh_seed1.json").write_text((runs / "ladder_100kmh_seed2.json").read_text())
    assert study._read_record(runs / "ladder_100kmh_seed1.json", ("ladder", 100.0, 1)) is None


def test_a_study_folder_of_other_options_is_not_resumed(serial, monkeypatch):
    out, _, _ = serial

    def boom(*a, **k):
        raise AssertionError("a run started")
    monkeypatch.setattr(study, "_run_one_safe", boom)
    with pytest.raises(output.OutputError, match="another run options.*--overwrite"):
        study.run_study(_case(), SPEEDS, ["ladder"], SEEDS, out_dir=out, n_cars=2)
    c = _case()
    c["train"] = dict(c["train"], car_length_m=20.0)
    with pytest.raises(output.OutputError, match="another case"):
        study.run_study(c, SPEEDS, ["ladder"], SEEDS, out_dir=out, **KW)


def test_overwrite_discards_the_stored_study(serial, tmp_path):
    src, _, _ = serial
    out = tmp_path / "again"
    shutil.copytree(src, out)
    # the broken track's runs fail at once: a study that costs nothing to run
    st = study.run_study(_case(), SPEEDS, ["broken"], SEEDS, out_dir=out, overwrite=True, n_cars=2)
    assert sorted(p.name for p in (out / "runs").iterdir()) == ["broken_100kmh_seed1.error.json",
                                                                 "broken_100kmh_seed2.error.json"]
    assert json.loads((out / "study_manifest.json").read_text())["run_options"] == {"n_cars": 2}
    assert len(st["failed"]) == 2 and not any(p.name.startswith(".") for p in out.iterdir())


def test_bad_parallel_options_name_the_argument(capsys):
    with pytest.raises(ValueError, match="workers"):
        study.run_study(CASE, SPEEDS, ["ladder"], SEEDS, workers=2, scheduler="tcp://127.0.0.1:1")
    with pytest.raises(ValueError, match="scheduler"):
        study.run_study(CASE, SPEEDS, ["ladder"], SEEDS, scheduler="")
    # nothing listens there: an error naming the scheduler (after the connect timeout, 2 s here)
    import dask
    with dask.config.set({"distributed.comm.timeouts.connect": "2s"}):
        with pytest.raises(ValueError, match="scheduler: no Dask scheduler answered"):
            study.run_study(CASE, SPEEDS, ["ladder"], SEEDS, scheduler="tcp://127.0.0.1:9", **KW)
    from tblad.cli import main
    assert main(["sweep", str(CASE), "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"]) == 1
    assert main(["sweep", str(CASE), "--out", str(CASE)]) == 4  # an output over an input
    assert "input files" in capsys.readouterr().err


@pytest.mark.slow
def test_a_running_scheduler_and_the_progress_bar(tmp_path, capsys):
    # the scheduler path (distributed.Client(address)) on a cluster started here; the runs are the
    # broken track's (they fail in the worker at once), so this costs the cluster's start only
    from distributed import LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as cl:
        st = study.run_study(_case(), SPEEDS, ["broken"], SEEDS, scheduler=cl.scheduler_address,
                             out_dir=tmp_path / "s", progress=True, **KW)
        # the worker outlives the study: it built the bridge for the runs (their track then failed)
        # and dropped it at the study's end
        from distributed import Client

        from tblad import model_cache
        with Client(cl) as client:
            left = client.run(model_cache.stats)
        assert [w["entries"] for w in left.values()] == [[]]
        assert st["provenance"]["model_cache"]["bridge_and_track_builds"] == 1
    assert len(st["failed"]) == 2 and st["provenance"]["scheduler"] == cl.scheduler_address
    err = capsys.readouterr().err
    assert "tblad study" in err and "2/2" in err and "failed=2" in err


def test_the_report_reads_the_study_and_the_runs(serial, tmp_path):
    # python -m tblad.report OUT after the main job: the two runs' summary.json and the sweep's
    # sweep.json and study.json (a run record stands in for a run's summary: it is one)
    from tblad import report
    src, st, _ = serial
    out = tmp_path / "out"
    shutil.copytree(src, out / "sweep")
    output.atomic_write_json(out / "sweep" / "sweep.json", study.mean_sweep(st))
    rec = (src / "runs" / "ladder_100kmh_seed1.json").read_text()
    for name in ("ladder_80kmh", "slab_80kmh"):
        (out / name).mkdir()
        (out / name / "summary.json").write_text(rec)
    s = report.build(out)
    written = json.loads((out / "summary.json").read_text())
    assert written["provenance"]["tblad_version"] and written["over_seeds"]["seeds"] == SEEDS
    assert written["ladder_80kmh"]["deck_level_db"] == json.loads(rec)["deck_level_db"] == s["ladder_80kmh"]["deck_level_db"]
    assert "| quantity |" in (out / "paper_comparison.md").read_text()
    table = (out / "paper_comparison.csv").read_text().splitlines()
    assert table[0] == "key,quantity,paper,tblad_ladder,tblad_slab,ratio" and len(table) == 1 + len(report.PAPER)
    assert not any(p.name.startswith(".") for p in out.iterdir())


_WORKER_PROBE = '''
import json, os, sys
import dask
from distributed import Client
from tblad import case_study as cs, study

def probe():
    return {"trim": os.environ.get("MALLOC_TRIM_THRESHOLD_"), "omp": os.environ.get("OMP_NUM_THREADS"),
            "profile": dask.config.get("distributed.worker.profile.enabled"),
            "imported": [m for m in study.WORKER_MODULES if m in sys.modules], "parent": os.getppid()}

def run_and_list(case):
    before = {m for m in sys.modules if m.startswith("tblad")}
    status, value = study._run_one_safe(case, "ladder", 100.0, 1, {"n_cars": 1})
    return status, sorted({m for m in sys.modules if m.startswith("tblad")} - before)

if __name__ == "__main__":
    with study._local_cluster(2) as cluster, Client(cluster) as client:
        before = client.run(probe)
        ran = client.submit(run_and_list, cs.load_case(sys.argv[1]), pure=False).result()
    print(json.dumps({"workers": list(before.values()), "run": ran, "me": os.getpid(),
                      "trim_here": os.environ.get("MALLOC_TRIM_THRESHOLD_")}))
'''


@pytest.mark.slow
@pytest.mark.parametrize("trim, in_worker", [("65536", None), ("131072", "131072")])
def test_the_local_cluster_starts_its_workers_with_the_run_modules_and_this_allocator(tmp_path, trim, in_worker):
    # The study's local cluster (a real one, in a fresh interpreter): its workers are forked from
    # one fork server (their parent is not this process), which imported study.WORKER_MODULES
    # before any task ran; a run then imports no other tblad module (the list is whole); the
    # profiler is off; distributed's other pre-spawn settings are kept (OMP_NUM_THREADS=1). The
    # worker's environment does not get distributed's MALLOC_TRIM_THRESHOLD_ (65536: glibc then
    # keeps its dynamic trim threshold, as in the serial process), not even when the caller's
    # environment holds that value (as a Nanny of distributed's defaults leaves it there); a value
    # of the caller's own (131072) is passed on.
    import os
    import subprocess
    import sys
    script = tmp_path / "probe_cluster.py"
    script.write_text(_WORKER_PROBE)
    env = dict(os.environ, MALLOC_TRIM_THRESHOLD_=trim)
    out = subprocess.run([sys.executable, str(script), str(CASE)], env=env, capture_output=True, text=True,
                         timeout=600, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-3000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert len(got["workers"]) == 2
    for w in got["workers"]:
        assert w["trim"] == in_worker and w["omp"] == "1" and w["profile"] is False
        assert w["imported"] == list(study.WORKER_MODULES)
        assert w["parent"] != got["me"]
    assert len({w["parent"] for w in got["workers"]}) == 1  # the one fork server
    assert got["run"] == ["ok", []]
    assert got["trim_here"] == trim  # the caller's environment is left as it was


@pytest.mark.slow
def test_an_interrupted_first_run_closes_the_starting_cluster():
    # The local cluster starts in a thread while this process runs the study's first run; Ctrl-C
    # during that run (KeyboardInterrupt) goes on to the caller only after the cluster, once up,
    # and the client the start thread connected to it are closed: no worker process is left (a worker names itself "dask worker [address]"; the fork
    # server and multiprocessing's resource tracker outlive a cluster). A real cluster of 1 worker.
    import psutil
    from distributed.core import Status

    def workers_left():
        found = set()
        for p in psutil.Process().children(recursive=True):
            with contextlib.suppress(psutil.Error):
                if " ".join(p.cmdline()).startswith("dask worker"):
                    found.add(p.pid)
        return found
    before = workers_left()
    seen = {}

    def interrupted():
        import time
        while not seen.get("up"):  # the interruption comes once the worker process is up
            seen["up"] = bool(workers_left() - before)
            time.sleep(0.05)
        raise KeyboardInterrupt
    from distributed import Client
    clients = []

    def connect(cluster):  # what the study does once the cluster is up: connect, hand out runs
        clients.append(Client(cluster))
        return (clients[-1],)
    with pytest.raises(KeyboardInterrupt):
        study._local_cluster_while(1, interrupted, connect)
    assert workers_left() - before == set()
    assert [c.status for c in clients] == ["closed"]
    # without the interruption it returns the running cluster, how long its start took (s) and
    # what the connection returned
    cluster, start_s, got = study._local_cluster_while(1, None, connect)
    with cluster, got[0]:
        assert cluster.status == Status.running and len(cluster.workers) == 1 and start_s > 0
        assert got[0].status == "running" and got[0] is clients[-1]

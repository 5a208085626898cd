"""docs/validation.md §7, the 10-seed study of the case study, against the runs it was made from.

The study's 140 runs (7 speeds × 2 tracks × 10 seeds, 6 cars each) take about an hour on two cores,
too long for the suite. Its per-run numbers are kept in tests/python/data/study_metro_10_seeds.csv
(extracted from the runs' summaries by tools/study_tables.py). Two checks make every number of §7
traceable to the code:

* the doc holds what tools/study_tables.py computes from the stored runs: each table row
  verbatim, each statement's number as printed (statistics over the seeds: mean and standard
  deviation with ddof = 1, as tblad.study);
* the stored runs are what this version of the code gives: one of them (ladder, 80 km/h, seed 1) is
  rerun through tblad.study and must reproduce its stored row (heavy: one 6-car run). The summary
  rounds the levels to 0.001 dB, so they must agree to that; the other maxima to 1e-9 relative (the
  regression pin's tolerance: the same code on the same machine gives the same numbers).
"""
import importlib.util
import math
import re
from pathlib import Path

import pytest

from tblad import study

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "python" / "data" / "study_metro_10_seeds.csv"
DOC = (ROOT / "docs" / "validation.md").read_text()
SECTION = DOC[DOC.index("## 7. The paper's case study"):DOC.index("## 7b.")]
FLAT = " ".join(SECTION.split())  # the prose, its line breaks as spaces

_spec = importlib.util.spec_from_file_location("study_tables", ROOT / "tools" / "study_tables.py")
st_tool = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(st_tool)


@pytest.fixture(scope="module")
def stored():
    return st_tool.Study(st_tool.read_data(DATA))


def test_the_stored_study_is_complete(stored):
    assert stored.speeds == [40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0]
    assert stored.seeds == list(range(1, 11))
    assert len(stored.runs) == 140


@pytest.mark.parametrize("table", ["level_table", "spectrum_table", "maxima_table"])
def test_section_7_tables_are_the_stored_runs_statistics(stored, table):
    lines = getattr(st_tool, table)(stored)
    missing = [ln for ln in lines if ln not in SECTION]
    assert not missing, "\n".join(missing)


def test_section_7_statements_are_the_stored_runs_statistics(stored):
    missing = {k: v for k, v in st_tool.statements(stored).items() if v not in FLAT}
    assert not missing, missing


@pytest.mark.heavy  # one 6-car run of the case's default, 20-40 s on the shared 2 cores
@pytest.mark.validation
def test_a_stored_run_is_what_this_version_gives(stored, tmp_path):
    study.run_study(ROOT / "examples" / "paper_ladder.json", [80.0], ["ladder"], [1], out_dir=tmp_path,
                    progress=False)
    (row,) = st_tool.extract(tmp_path / "runs")
    ref = stored.runs["ladder", 80.0, 1]
    bad = []
    for k, v in row.items():
        if k in ("track", "speed_kmh", "seed"):
            continue
        r = ref[k]
        if isinstance(v, str) or (isinstance(r, float) and math.isnan(r)):
            assert v == "" and math.isnan(r), k
            continue
        tol = 1e-12 if re.search(r"(_db|band_.*_hz)$", k) else 1e-9 * abs(r)
        if not abs(v - r) <= tol:
            bad.append(f"{k}: {v!r} against the stored {r!r}")
    assert not bad, "\n".join(bad)

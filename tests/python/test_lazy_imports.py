"""The deferred imports of tblad._lazy: what a run needs only after its time loop (scipy.signal for
the postprocessing, xarray and h5netcdf for the results file) is not imported while the case is
built, and is imported on a second thread while the loop runs (run_case), so that its import time
(≈ 1 s of the ≈ 4 s of `tblad run` on the TB/T case) overlaps the loop. Not a physics check: it
holds the structure the end-to-end time depends on (bench/README.md, "tblad run end to end")."""
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from tblad import case_study as cs

ROOT = Path(__file__).resolve().parents[2]


def _fresh(code):
    """Runs ``code`` in a fresh interpreter (nothing imported yet) and returns its stdout."""
    out = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_building_a_case_imports_none_of_the_post_run_libraries():
    got = _fresh("""
        import sys
        from tblad import case_study as cs
        cm = cs.build_case(cs.load_case("examples/paper_ladder_tbt3352.json"), speed_kmh=80.0)
        print(sorted(m for m in ("scipy.signal", "scipy.integrate", "scipy.stats", "xarray", "h5netcdf")
                     if m in sys.modules))
    """)
    assert got.strip() == "[]"


def test_a_lazy_module_is_imported_on_first_use_and_then_is_the_module():
    got = _fresh("""
        import sys
        from tblad._lazy import LazyModule
        m = LazyModule("colorsys")
        print("colorsys" in sys.modules, repr(m))
        print(m.rgb_to_hsv(1.0, 0.0, 0.0), "colorsys" in sys.modules, repr(m))
        import colorsys
        print(m.rgb_to_hsv is colorsys.rgb_to_hsv)
    """).splitlines()
    assert got[0] == "False <LazyModule 'colorsys' (not yet imported)>"
    assert got[1] == "(0.0, 1.0, 1.0) True <LazyModule 'colorsys' (imported)>"
    assert got[2] == "True"


def test_prefetch_imports_on_a_thread_and_skips_what_is_imported():
    got = _fresh("""
        import sys, threading
        from tblad._lazy import prefetch
        t = prefetch(["colorsys", "sys", "tblad_no_such_module"])
        print(isinstance(t, threading.Thread) and t.daemon)
        t.join()
        print("colorsys" in sys.modules, "tblad_no_such_module" in sys.modules)
        print(prefetch(["colorsys", "sys"]))
    """).splitlines()
    # a module that fails to import is left to fail where it is used, not on the thread
    assert got == ["True", "True False", "None"]


def test_prefetching_shortens_the_switch_interval_in_its_block_and_joins_after():
    got = _fresh("""
        import sys
        from tblad._lazy import prefetching
        before = sys.getswitchinterval()
        with prefetching(["colorsys"]):
            inside = sys.getswitchinterval()
        print(inside <= 1e-4, sys.getswitchinterval() == before, "colorsys" in sys.modules)
        with prefetching(["colorsys"]):  # nothing left to import: the interval is left alone
            print(sys.getswitchinterval() == before)
    """).splitlines()
    assert got == ["True True True", "True"]


def test_run_case_refuses_a_prefetch_that_is_not_module_names():
    for bad in ("xarray", [1], [""]):
        with pytest.raises(ValueError, match="prefetch must be a sequence of module names"):
            cs.run_case(ROOT / "examples/paper_ladder_tbt3352.json", prefetch=bad)


def test_the_post_run_modules_are_what_the_run_imports_after_the_loop():
    """run_case prefetches scipy.signal always and the writers with an output folder; after a run
    with one, all of them are imported and the interpreter's switch interval is restored."""
    got = _fresh("""
        import sys, tempfile
        from tblad import case_study as cs
        before = sys.getswitchinterval()
        with tempfile.TemporaryDirectory() as d:
            cs.run_case("examples/paper_ladder_tbt3352.json", n_cars=1, out_dir=d + "/run")
        print(sorted(m for m in ("scipy.signal", "xarray", "h5netcdf") if m in sys.modules))
        print(sys.getswitchinterval() == before)
    """).splitlines()
    assert got == ["['h5netcdf', 'scipy.signal', 'xarray']", "True"]
    assert cs._POST_RUN_MODULES == ("scipy.signal",) and cs._WRITER_MODULES == ("xarray", "h5netcdf")

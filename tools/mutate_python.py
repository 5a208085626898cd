#!/usr/bin/env python3
"""Mutation testing of tblad's Python physics modules with mutmut 3 (docs/mutation.md, "Python").

mutmut 3 copies the sources to a ``mutants/`` folder and imports them from there. In this checkout
that does not work as it stands: the editable install (scikit-build-core) puts an import hook on
``sys.meta_path`` that sends every ``tblad.*`` import to python/tblad, whatever ``sys.path`` says,
and mutmut derives a module's name from its path with only a ``src/`` prefix stripped
(python/tblad/levels.py would be ``python.tblad.levels``). So this script:

* lays out a scratch workspace (a temporary folder, or ``--workdir``) in the layout mutmut expects:
  ``src/tblad`` (python/tblad and the installed compiled core ``_core*.so``), ``tests/python``,
  ``examples/``, ``bench/``, ``docs/`` (read by tests) and a ``pyproject.toml`` holding this project's pytest settings and a
  ``[tool.mutmut]`` section for the chosen modules and their test files;
* runs mutmut there in a Python whose editable-install hook is taken off ``sys.meta_path`` (and
  python/ off ``sys.path``), so that ``import tblad`` finds the mutated copy; mutmut's own check
  (a forced-fail run) confirms that before any mutant is tried;
* generates the mutants, keeps those in the physics functions listed in MODULES below (argument
  checks, ``raise`` statements and the ``if`` tests that only guard a ``raise``, output formatting
  and plotting left out), draws ``--sample`` of them per module with ``--seed``, runs mutmut on those
  and writes the verdicts (killed / survived / timeout / no tests / ...) with each mutant's diff.

The working tree is never modified (mutants live in the workspace only). mutmut does not mutate
module-level code (parameter tables, constants) or decorated functions (``functools.lru_cache``:
levels._band_sos, levels._weighting_sos), so those are outside this sample.

Usage (needs ``pip install mutmut==3.10.0``; this script uses a few of its internals):

    python3 tools/mutate_python.py --modules levels psd --sample 12 --seed 1 \
        --timeout 60 --report docs/mutation_python.json
    python3 tools/mutate_python.py --modules levels --list        # the eligible mutants only

``--known-killed FILE``: a JSON list of mutant signatures (module, function, the diff's changed
lines) that the tests are known to kill; those present in the generated set are run as well, and
the script exits 1 if one of them is not killed (a test that stopped catching it). Signatures that
are no longer generated (the code changed) are reported, not failed. ``--write-known-killed FILE``
writes the signatures of the killed mutants of this run.
"""
from __future__ import annotations

import argparse
import ast
import fnmatch
import importlib.util
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "python" / "tblad"
MUTMUT_VERSION = "3.10"  # the internals used below (generation, results, diffs) are 3.10's

# module -> (file under python/tblad, test files that exercise it, functions to mutate, to leave out)
# Function names: ``name`` or ``Class.method``; fnmatch patterns.
MODULES = {
    "levels": ("levels.py", ["test_levels.py", "test_evaluation.py"],
               ["*"], ["_check_*", "_json_db"]),
    "evaluation": ("evaluation.py", ["test_evaluation.py", "test_vehicle.py"],
                   ["*"], ["_check_*", "_round", "Evaluation.to_dict"]),
    "psd": ("irregularity/psd.py",
            ["test_irregularity.py", "test_irregularity_validation.py", "test_references.py",
             "test_roughness.py"],
            ["*"], ["_check_component", "TabulatedPsd.__repr__"]),
    "sampling": ("irregularity/sampling.py",
                 ["test_irregularity.py", "test_irregularity_validation.py", "test_roughness.py"],
                 ["*"], ["max_points", "SampleSizeError.*", "_limit_text", "_positive"]),
    "moving_load": ("moving_load.py",
                    ["test_references.py", "test_properties.py", "test_bridge.py", "test_foundation.py"],
                    ["*"], []),
    "vehicle": ("vehicle.py", ["test_vehicle.py"],
                ["car_params", "vehicle_spec", "build_vehicle", "build_train", "static_wheel_loads",
                 "modes", "ModeTable.find", "ModeTable.dominant_dofs", "ModeTable.paper_comparison"], []),
    "track": ("track.py", ["test_track.py", "test_properties.py"],
              ["spec_from_definition", "build_track", "summary", "point_load", "harmonic_response",
               "support_force", "mass_spring_estimates", "isolation_curves"], []),
    "bridge": ("bridge.py", ["test_bridge.py", "test_references.py", "test_properties.py"],
               ["modal_damping", "build", "_subset", "_shear_modulus", "mode_table", "static_deflection",
                "_newmark", "_mid_spans", "moving_load_modal", "moving_load_frame", "box_girder_section"],
               []),
}

# tests for every module: those written for the survivors of a sample (docs/mutation.md)
COMMON_TESTS = ["test_mutation_kills.py", "test_mutation_kills_seed2.py"]
# folders the tests read through the repository root (ROOT / "examples", ...)
DATA_DIRS = ["examples", "bench", "docs"]

# Runs inside the workspace: takes the editable install's import hook away, then drives mutmut.
_BOOT = r'''
import json, os, sys
repo_python = sys.argv[1]
sys.meta_path[:] = [f for f in sys.meta_path if "ScikitBuild" not in type(f).__name__
                    and not type(f).__module__.startswith("_editable")]
sys.path[:] = [p for p in sys.path if os.path.realpath(p or ".") != os.path.realpath(repo_python)]
mode = sys.argv[2]
if mode == "generate":
    from mutmut.configuration import config, get_mutants_dir
    from mutmut.mutation.trampoline import set_mutant_under_test
    from mutmut.utils.file_utils import copy_src_dir, copy_also_copy_files, setup_source_paths
    from mutmut.__main__ import create_mutants, store_lines_covered_by_tests
    set_mutant_under_test("mutant_generation")
    config()
    os.makedirs(get_mutants_dir(), exist_ok=True)
    copy_src_dir(); copy_also_copy_files(); setup_source_paths(); store_lines_covered_by_tests()
    create_mutants(1)
if mode in ("generate", "collect"):
    from mutmut.utils.file_utils import walk_mutatable_files
    from mutmut.mutation.data import SourceFileMutationData
    from mutmut.mutation.diff_apply import get_diff_for_mutant
    from mutmut.stats import status_by_exit_code
    wanted = set(json.loads(open(sys.argv[4]).read())) if mode == "collect" else None
    out = {}
    for path in walk_mutatable_files():
        m = SourceFileMutationData(path=path)
        m.load()
        for k, code in m.exit_code_by_key.items():
            if wanted is not None and k not in wanted:
                continue
            span = m.source_span_by_key.get(k)
            rec = {"path": str(path), "line": span.start_line if span else None,
                   "end_line": span.end_line if span else None, "status": status_by_exit_code[code]}
            if wanted is not None:
                rec["diff"] = get_diff_for_mutant(k, path=path)
            out[k] = rec
    with open(sys.argv[3], "w") as fh:
        json.dump(out, fh)
elif mode == "run":
    from mutmut.__main__ import cli
    names = json.loads(open(sys.argv[3]).read())
    cli.main(["run", "--max-children", "1", *names], prog_name="mutmut", standalone_mode=True)
'''


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"no TOML for {v!r}")


def _pytest_settings() -> dict:
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]


def make_workspace(work: Path, modules: list, timeout_s: float) -> None:
    """The src/ layout mutmut expects, with the installed compiled core beside the sources."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".pytest_cache", ".hypothesis")
    shutil.copytree(PKG, work / "src" / "tblad", ignore=ignore)
    spec = importlib.util.find_spec("tblad._core")  # the editable install's map: site-packages
    if spec is None or not spec.origin or not os.path.isfile(spec.origin):
        sys.exit("mutate_python: the compiled core tblad._core is not installed (tools/setup.sh)")
    shutil.copy2(spec.origin, work / "src" / "tblad" / Path(spec.origin).name)
    bin_dir = Path(spec.origin).parent / "bin"
    if bin_dir.is_dir():
        shutil.copytree(bin_dir, work / "src" / "tblad" / "bin", dirs_exist_ok=True)
    shutil.copytree(ROOT / "tests" / "python", work / "tests" / "python", ignore=ignore)
    for extra in DATA_DIRS:  # what tests read through the repository root
        if (ROOT / extra).is_dir():
            shutil.copytree(ROOT / extra, work / extra, ignore=ignore)
    tests = sorted({f"tests/python/{t}" for m in modules for t in MODULES[m][1] + COMMON_TESTS})
    lines = ["[tool.pytest.ini_options]"]
    lines += [f"{k} = {_toml_value(v)}" for k, v in _pytest_settings().items()]
    lines += ["", "[tool.mutmut]",
              f"source_paths = {_toml_value(['src/tblad/'])}",
              f"only_mutate = {_toml_value(['src/tblad/' + MODULES[m][0] for m in modules])}",
              f"also_copy = {_toml_value([d + '/' for d in DATA_DIRS if (ROOT / d).is_dir()])}",
              f"pytest_add_cli_args_test_selection = {_toml_value(tests)}",
              # messages and labels: not physics; their mutants would swamp the sample
              f"disable_mutation_types = {_toml_value(['string'])}",
              # a mutant's CPU-time limit: 2 x (its tests' clean time + timeout_s)
              f"timeout_constant = {float(timeout_s)!r}", "timeout_multiplier = 1.0",
              "use_git_change_detection = false", ""]
    (work / "pyproject.toml").write_text("\n".join(lines))


def _boot(work: Path, *args: str, log=None, timeout=None) -> int:
    env = dict(os.environ)
    env.pop("MUTANT_UNDER_TEST", None)
    env.setdefault("PYTHONHASHSEED", "0")
    proc = subprocess.run([sys.executable, "-c", _BOOT, str(ROOT / "python"), *args], cwd=work, env=env,
                          stdout=log, stderr=subprocess.STDOUT if log else None, timeout=timeout)
    return proc.returncode


def _function_of(key: str) -> str:
    """tblad.levels.x_overall_level__mutmut_5 -> overall_level; ...xǁPSDǁvariance__mutmut_3 -> PSD.variance"""
    name = key.rpartition(".")[2].partition("__mutmut_")[0]
    if name.startswith("xǁ"):
        return ".".join(p for p in name[2:].split("ǁ") if p)
    return name[2:]


def _guard_lines(source: str) -> set:
    """Lines of argument checks: ``raise`` statements and the tests of ``if``s whose body only raises."""
    lines = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Raise):
            lines.update(range(node.lineno, node.end_lineno + 1))
        elif isinstance(node, ast.If) and node.body and all(isinstance(s, ast.Raise) for s in node.body):
            lines.update(range(node.test.lineno, node.test.end_lineno + 1))
    return lines


def eligible(generated: dict, module: str) -> list:
    rel, _tests, include, exclude = MODULES[module]
    guards = _guard_lines((PKG / rel).read_text())
    out = []
    for key, rec in generated.items():
        if rec["path"] != f"src/tblad/{rel}":
            continue
        fn = _function_of(key)
        if not any(fnmatch.fnmatchcase(fn, p) for p in include) or any(fnmatch.fnmatchcase(fn, p) for p in exclude):
            continue
        if rec["line"] is not None and rec["line"] in guards:
            continue
        out.append(key)
    return sorted(out, key=lambda k: (k.partition("__mutmut_")[0], int(k.rpartition("_")[2])))


def _changed_lines(diff: str) -> list:
    """The diff's removed (-) and added (+) lines, without the file headers."""
    return [ln.rstrip() for ln in diff.splitlines() if ln[:1] in "+-" and not ln.startswith(("+++", "---"))]


def signature(module: str, key: str, diff: str) -> dict:
    """What identifies a mutant across edits elsewhere in the file (its number does not)."""
    return {"module": module, "function": _function_of(key),
            "change": [ln[0] + ln[1:].strip() for ln in _changed_lines(diff)]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--modules", nargs="+", default=list(MODULES), choices=list(MODULES))
    ap.add_argument("--sample", type=int, default=12, help="mutants drawn per module (0: all eligible)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=60.0,
                    help="seconds added to a mutant's test time for its CPU-time limit (see above)")
    ap.add_argument("--report", type=Path, help="JSON report (verdicts, diffs, scores)")
    ap.add_argument("--mutants", nargs="+", help="run these mutant names (as in a report) instead of a sample")
    ap.add_argument("--known-killed", type=Path, help="JSON list of signatures that must stay killed")
    ap.add_argument("--write-known-killed", type=Path, help="write the killed mutants' signatures here")
    ap.add_argument("--list", action="store_true", help="list the eligible mutants and stop")
    ap.add_argument("--workdir", type=Path, help="workspace (kept); default: a temporary folder, removed")
    ap.add_argument("--log", type=Path, help="mutmut's output (default: the workspace's mutmut.log)")
    args = ap.parse_args(argv)

    try:
        import mutmut  # noqa: F401
        from importlib.metadata import version
        mv = version("mutmut")
    except ImportError:
        print("mutate_python: mutmut is not installed: python3 -m pip install mutmut==3.10.0", file=sys.stderr)
        return 2
    if not mv.startswith(MUTMUT_VERSION + "."):
        print(f"mutate_python: mutmut {mv} found; this script uses mutmut {MUTMUT_VERSION}'s internals",
              file=sys.stderr)
        return 2

    # a terminated run still removes its workspace (and its mutmut child: subprocess.run kills it)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    t0 = time.monotonic()
    work = args.workdir.resolve() if args.workdir else Path(tempfile.mkdtemp(prefix="tblad-mutmut-"))
    if args.workdir and work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True, exist_ok=True)
    try:
        make_workspace(work, args.modules, args.timeout)
        log_path = args.log or work / "mutmut.log"
        with open(log_path, "w") as log:
            if _boot(work, "generate", str(work / "generated.json"), log=log) != 0:
                print(f"mutate_python: mutant generation failed ({log_path}):", file=sys.stderr)
                print(log_path.read_text()[-3000:], file=sys.stderr)
                return 2
        generated = json.loads((work / "generated.json").read_text())
        by_module = {m: eligible(generated, m) for m in args.modules}
        if args.list:
            for m, keys in by_module.items():
                print(f"{m}: {len(keys)} eligible mutants")
                for k in keys:
                    print(f"  {k}  (line {generated[k]['line']})")
            return 0
        module_of = {k: m for m, keys in by_module.items() for k in keys}
        if args.mutants:
            chosen = [k for k in args.mutants if k in generated]
            missing = sorted(set(args.mutants) - set(chosen))
            if missing:
                print("mutate_python: not generated (the code changed?):", *missing, sep="\n  ")
            for k in chosen:
                module_of.setdefault(k, next((m for m in args.modules
                                              if generated[k]["path"] == f"src/tblad/{MODULES[m][0]}"), "?"))
        else:
            rng = random.Random(args.seed)
            chosen = []
            for m in args.modules:
                keys = by_module[m]
                chosen += keys if args.sample <= 0 or args.sample >= len(keys) else sorted(
                    rng.sample(keys, args.sample), key=keys.index)
        sampled = set(chosen)

        known = json.loads(args.known_killed.read_text()) if args.known_killed else []
        known_keys = {}
        if known:
            # signatures need diffs: collect them for every eligible mutant of the functions named
            names = {(s["module"], s["function"]) for s in known}
            cand = [k for k, m in module_of.items() if (m, _function_of(k)) in names]
            (work / "cand.json").write_text(json.dumps(cand))
            _boot(work, "collect", str(work / "cand_diffs.json"), str(work / "cand.json"))
            cand_diffs = json.loads((work / "cand_diffs.json").read_text())
            for s in known:
                hit = [k for k in cand if signature(module_of[k], k, cand_diffs[k]["diff"]) == s]
                known_keys[json.dumps(s, ensure_ascii=False)] = hit[0] if hit else None
            chosen += [k for k in known_keys.values() if k and k not in sampled]

        (work / "chosen.json").write_text(json.dumps(chosen))
        with open(log_path, "a") as log:
            rc = _boot(work, "run", str(work / "chosen.json"), log=log)
        _boot(work, "collect", str(work / "results.json"), str(work / "chosen.json"))
        results = json.loads((work / "results.json").read_text())
        if rc != 0 or any(results.get(k, {}).get("status") == "not checked" for k in chosen):
            print(f"mutate_python: mutmut run failed (exit {rc}); its output ({log_path}):", file=sys.stderr)
            print(log_path.read_text()[-4000:], file=sys.stderr)
            return 2

        mutants = []
        for k in chosen:
            r = results[k]
            mutants.append({"name": k, "module": module_of[k], "function": _function_of(k),
                            "line": r["line"], "status": r["status"], "sampled": k in sampled,
                            "change": _changed_lines(r["diff"]), "diff": r["diff"]})
        scores = {}
        for m in args.modules:
            mine = [x for x in mutants if x["module"] == m and x["sampled"]]
            counts = {}
            for x in mine:
                counts[x["status"]] = counts.get(x["status"], 0) + 1
            detected = counts.get("killed", 0) + counts.get("timeout", 0)
            scores[m] = {"eligible": len(by_module[m]), "sampled": len(mine), **counts,
                         "score": round(detected / len(mine), 3) if mine else None}
        wall = time.monotonic() - t0
        what = f"{len(chosen)} named mutants" if args.mutants else f"seed {args.seed}, {args.sample} per module"
        print(f"mutmut {mv}, {what}, {wall:.0f} s")
        for m, s in scores.items():
            rest = ", ".join(f"{v} {k}" for k, v in s.items() if k not in ("eligible", "sampled", "score"))
            print(f"  {m:12s} {s['sampled']:3d} of {s['eligible']:4d} eligible: {rest}; score {s['score']}")
        for x in mutants:
            if x["status"] != "killed":
                print(f"\n{x['status'].upper()}: {x['name']} ({x['module']}.{x['function']}, line {x['line']})")
                print("\n".join(x["change"]))
        failed = []
        for s, k in known_keys.items():
            if k is None:
                print(f"known-killed, no longer generated (not failed): {s}")
            elif results[k]["status"] not in ("killed", "timeout"):
                failed.append(k)
        if args.report:
            args.report.parent.mkdir(parents=True, exist_ok=True)
            args.report.write_text(json.dumps({
                "tool": f"mutmut {mv} via tools/mutate_python.py", "seed": args.seed,
                "sample_per_module": args.sample, "timeout_s": args.timeout,
                "wall_s": round(wall, 1), "scores": scores,
                "mutants": [{k: v for k, v in x.items() if k != "diff"} for x in mutants]}, indent=1,
                ensure_ascii=False) + "\n")
        if args.write_known_killed:
            sigs = [signature(x["module"], x["name"], x["diff"]) for x in mutants
                    if x["status"] in ("killed", "timeout")]
            args.write_known_killed.write_text(json.dumps(sigs, indent=1, ensure_ascii=False) + "\n")
        if failed:
            print("mutate_python: known-killed mutants survived (a test stopped catching them):",
                  *failed, sep="\n  ", file=sys.stderr)
            return 1
        return 0
    finally:
        if not args.workdir:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())

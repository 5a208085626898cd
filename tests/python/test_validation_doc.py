"""docs/validation_index.md stays true to the tests and to docs/validation.md (text only, < 1 s).

The index lists every number of docs/validation.md with the test that asserts it. Here:
* every test it names exists: the file, and in it the pytest function (``def name``) or the C++
  case (``TEST(name)`` / ``TEST_IDA(name)``), so a renamed or deleted test fails;
* every other repository path it names (bench/, tools/, examples/) exists;
* its tables are well formed: six cells, unique ids, a known status, a test named where the status
  says a test holds the number, a reason where it says none does;
* its sections are the sections of docs/validation.md, and every section there has its rows here;
* the numbers the index marks "pin" are, as docs/validation.md prints them, the regression pin's
  values (tests/python/data/case_study_pin.json) rounded to the printed digits.
"""
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
INDEX = (ROOT / "docs" / "validation_index.md").read_text()
DOC = (ROOT / "docs" / "validation.md").read_text()
PIN = json.loads((ROOT / "tests" / "python" / "data" / "case_study_pin.json").read_text())

TEST_REF = re.compile(r"`(tests/(?:python|cpp)/[\w/]+\.(?:py|cpp))::(\w+)`")
PATH_REF = re.compile(r"`((?:bench|tools|examples)/[\w./-]+)`")
STATUSES = ("asserted", "bound", "digits", "pin", "printed", "bench", "not asserted")
NEEDS_TEST = ("asserted", "bound", "digits", "pin", "printed")


def _sections(text):
    """{heading: body} of the '## ' sections of a markdown text."""
    parts = re.split(r"^## (.+)$", text, flags=re.M)
    return {parts[i].strip(): parts[i + 1] for i in range(1, len(parts), 2)}


def _rows(body):
    """The data rows of the tables in a section body, as lists of cells (escaped pipes kept)."""
    rows = []
    for line in body.splitlines():
        if not line.startswith("| ") or line.startswith("| id ") or set(line) <= set("|- "):
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        rows.append(cells)
    return rows


INDEX_SECTIONS = {h: b for h, b in _sections(INDEX).items()}
ROWS = [(h, r) for h, b in INDEX_SECTIONS.items() for r in _rows(b)]


def test_every_test_named_exists():
    refs = sorted(set(TEST_REF.findall(INDEX)))
    assert len(refs) > 100
    missing = []
    sources = {}
    for path, name in refs:
        f = ROOT / path
        if not f.is_file():
            missing.append(f"{path} (no such file)")
            continue
        text = sources.setdefault(path, f.read_text())
        if path.endswith(".py"):
            found = re.search(rf"^(?:async )?def {name}\(", text, flags=re.M)
        else:
            found = re.search(rf"^TEST(?:_IDA)?\({name}\)", text, flags=re.M)
        if not found:
            missing.append(f"{path}::{name}")
    assert not missing, "docs/validation_index.md names tests that do not exist:\n" + "\n".join(missing)


def test_every_path_named_exists():
    missing = [p for p in sorted(set(PATH_REF.findall(INDEX))) if not (ROOT / p).exists()]
    assert not missing, missing


def test_rows_are_well_formed():
    assert len(ROWS) > 150
    ids, bad = set(), []
    for heading, cells in ROWS:
        if len(cells) != 6:
            bad.append(f"{heading}: {len(cells)} cells: {cells[:2]}")
            continue
        rid, _, _, tests, _, status = cells
        if rid in ids:
            bad.append(f"{rid}: duplicate id")
        ids.add(rid)
        kind = next((s for s in STATUSES if status.startswith(s)), None)
        if kind is None:
            bad.append(f"{rid}: unknown status {status!r}")
        elif kind in NEEDS_TEST and not TEST_REF.search(tests):
            bad.append(f"{rid}: status {kind!r} but no test named")
        elif kind == "not asserted" and len(status) < len("not asserted: ") + 10:
            bad.append(f"{rid}: 'not asserted' without a reason")
        elif kind == "bench" and not (PATH_REF.search(tests) or TEST_REF.search(tests)):
            bad.append(f"{rid}: 'bench' without the benchmark")
    assert not bad, "\n".join(bad)


def test_sections_match_validation_md():
    doc_headings = list(_sections(DOC))
    index_headings = list(INDEX_SECTIONS)
    unknown = [h for h in index_headings if not any(d.startswith(h) for d in doc_headings)]
    assert not unknown, f"index sections not in docs/validation.md: {unknown}"
    uncovered = [d for d in doc_headings if not any(d.startswith(h) for h in index_headings)]
    assert not uncovered, f"sections of docs/validation.md without rows in docs/validation_index.md: {uncovered}"


#: §7b's first table: row label → summary key of the pin (ladder and slab columns)
PIN_ROWS_7B = {
    "max mid-span deflection, side span (mm)": "span1_mid_deflection_max_mm",
    "max mid-span deflection, middle span (mm)": "span2_mid_deflection_max_mm",
    "max deck acceleration, side span, vertical (m/s²)": "deck_acc_vertical_max_ms2",
    "max deck acceleration, side span, lateral (m/s²)": "deck_acc_lateral_max_ms2",
    "max car-body acceleration, vertical (m/s²)": "carbody_acc_vertical_max_ms2",
    "max car-body acceleration, lateral (m/s²)": "carbody_acc_lateral_max_ms2",
    "max offload factor ΔP/P": "offload_factor_max",
    "max derailment factor Q/P": "derailment_factor_max",
}


def _printed_equals(printed, value):
    """The printed decimal is value rounded to its digits."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return abs(float(printed) - value) <= 0.5 * 10 ** -decimals * (1 + 1e-9)


def _pin_table_7b():
    """§7b's first table: its cells by row label, for the rows the pin holds."""
    section = next(b for h, b in _sections(DOC).items() if h.startswith("7b."))
    table = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and cells[0] in PIN_ROWS_7B:
            table.setdefault(cells[0], cells)  # the first table with such a row
    assert set(table) == set(PIN_ROWS_7B), set(PIN_ROWS_7B) - set(table)
    return table


def test_pinned_numbers_are_the_pins_values():
    table = _pin_table_7b()
    bad = []
    for label, key in PIN_ROWS_7B.items():
        _, _, ladder, slab, _ = table[label]
        for printed, track in ((ladder, "ladder"), (slab, "slab")):
            value = PIN[f"{track}_corresponding"][key]
            if not _printed_equals(printed, value):
                bad.append(f"§7b {label}, {track}: printed {printed}, pin {value:.6g}")
    # the model sizes the doc quotes from the pinned runs
    for text, value in (("5446 (ladder) / 3662 (slab) track–bridge DOFs",
                         (PIN["ladder_corresponding"]["dofs_track_bridge"], PIN["slab_corresponding"]["dofs_track_bridge"])),
                        ("5608 DOFs,\n9612 steps", (PIN["ladder_corresponding"]["dofs"], PIN["ladder_corresponding"]["steps"]))):
        numbers = tuple(int(n) for n in re.findall(r"\d+", text))
        if text not in DOC or numbers != value:
            bad.append(f"{text!r}: in the doc {text in DOC}, pin {value}")
    assert not bad, "\n".join(bad)


def test_the_ratios_to_the_paper_are_the_pins_over_the_papers_numbers():
    """§7b's last column: the pinned ladder value over the paper's printed one, at the printed digits."""
    table = _pin_table_7b()
    bad = []
    for label, key in PIN_ROWS_7B.items():
        _, paper, _, _, ratio = table[label]
        value = PIN["ladder_corresponding"][key] / float(paper)
        if not _printed_equals(ratio, value):
            bad.append(f"§7b {label}: printed ratio {ratio}, pin / paper {value:.4g}")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("status", STATUSES)
def test_the_status_keys_are_explained(status):
    assert f"**{status}**" in INDEX


def test_the_test_command_runs_the_cpp_tests_under_the_sanitizers():
    """Row 9.13: the C++ tests run under ASan + UBSan in the test command, and a report fails it.

    The result itself is the command's exit status (CI runs it); this checks the wiring that makes
    a report a failure: the sanitized build, abort_on_error / halt_on_error, the JUnit check that
    every selected entry ran, `set -e`, and that the entries left out are the three the doc names."""
    script = (ROOT / "tools" / "test.sh").read_text()
    assert re.search(r"^set -[a-z]*e", script, flags=re.M)
    assert "-DTBLAD_SANITIZE=ON" in script
    assert "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1" in script
    assert "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1" in script
    assert "require_all_ran build/asan/ctest-junit.xml" in script
    skip = re.search(r"^ASAN_SKIP='\^\(([\w|]+)\)\$'", script, flags=re.M)
    assert skip and set(skip.group(1).split("|")) == {"test_contact_law", "test_integrators", "test_rail_continuation"}
    row = next(line for line in DOC.splitlines() if line.startswith("| the C++ tests under AddressSanitizer"))
    assert all(name in row for name in skip.group(1).split("|"))
    # every C++ test executable is built for the sanitized run, except the three left out: an entry
    # registered but not built is "Not Run", which fails ctest
    built = set(re.search(r'^ASAN_TESTS="([^"]+)"', script, flags=re.M).group(1).split())
    executables = {p.stem for p in (ROOT / "tests" / "cpp").glob("test_*.cpp")}
    assert built == executables - set(skip.group(1).split("|")), (built ^ (executables - set(skip.group(1).split("|"))))
    n = len(executables)
    assert f"{n - 3} of the {n} executables" in row


def test_the_approach_rows_30_m_values_are_the_pins():
    """§6's approach row: its 30 m values (the first of each 30 / 60 / 120 m triple) are the pinned
    ladder run's (the same configuration), at the printed digits — so that a deliberate re-pin
    cannot leave the row quoting the superseded run."""
    row = next(line for line in DOC.splitlines() if line.startswith("| approach 30 / 60 / 120 m"))
    keys = {"deflection": "span1_mid_deflection_max_mm", "deck vertical": "deck_acc_vertical_max_ms2",
            "deck lateral": "deck_acc_lateral_max_ms2", "offload": "offload_factor_max",
            "Q/P": "derailment_factor_max", "car-body vertical": "carbody_acc_vertical_max_ms2"}
    bad = []
    for label, key in keys.items():
        m = re.search(re.escape(label) + r" ([0-9.]+) / ", row)
        if not m or not _printed_equals(m.group(1), PIN["ladder_corresponding"][key]):
            bad.append(f"{label}: printed {m and m.group(1)}, pin {PIN['ladder_corresponding'][key]:.6g}")
    m = re.search(r"car-body lateral ([0-9.]+) \(all\)", row)
    if not m or not _printed_equals(m.group(1), PIN["ladder_corresponding"]["carbody_acc_lateral_max_ms2"]):
        bad.append("car-body lateral")
    assert not bad, "\n".join(bad)


def _mutation_row(label):
    section = next(b for h, b in _sections(DOC).items() if h.startswith("9b."))
    line = next(ln for ln in section.splitlines() if ln.startswith("| " + label))
    return [c.strip() for c in line.strip().strip("|").split("|")]


def _pct(x):
    return f"{100 * x:.1f} %"


@pytest.mark.parametrize("report, label", [("mutation_python.json", "Python physics modules, seed 1"),
                                           ("mutation_python_seed2.json", "Python physics modules, seed 2")])
def test_the_python_mutation_scores_are_the_reports(report, label):
    """§9b's mutation table: each Python sample's row is what its report (docs/) holds — the
    verdicts before the new tests and each survivor's verdict after them — counted here, exactly."""
    d = json.loads((ROOT / "docs" / report).read_text())
    ms = d["mutants"]
    killed = sum(m["status"] == "killed" for m in ms)
    after_killed = killed + sum(m.get("after") == "killed" for m in ms)
    equivalent = len(ms) - after_killed
    # every survivor and every mutant without tests has its verdict after: killed or equivalent
    assert all(m.get("after") in ("killed", "equivalent", "survived") for m in ms if m["status"] != "killed")
    _, n, k, before, after_ke, after, without = _mutation_row(label)
    assert (int(n), int(k)) == (len(ms), killed)
    assert before == _pct(killed / len(ms))
    assert after_ke == f"{after_killed} / {equivalent}"
    assert after == _pct(after_killed / len(ms))
    assert without == ("100 %" if after_killed == len(ms) - equivalent else _pct(after_killed / (len(ms) - equivalent)))


@pytest.mark.parametrize("label, befores, afters", [("C++ core, seed 1", ["before"], ["after"]),
                                                    ("C++ core, seed 2", ["seed2", "seed2-more"],
                                                     ["seed2-after", "seed2-more-after"])])
def test_the_cpp_mutation_scores_are_the_reports(label, befores, afters):
    """§9b's C++ rows: docs/mutation.json's runs (the script's own counts), exactly. Seed 2 was run in
    two parts (the draw of 50, then the 10 the draw of 60 adds), each with its rerun."""
    runs = json.loads((ROOT / "docs" / "mutation.json").read_text())["runs"]
    count = lambda labels, k: sum(runs[x]["counts"][k] for x in labels)
    scored = sum(len(runs[x]["mutants"]) for x in befores) - count(befores, "build-failed") - count(befores, "equivalent")
    killed = count(befores, "killed") + count(befores, "timeout")
    _, n, k, b, after_ke, a, without = _mutation_row(label)
    assert (int(n), int(k)) == (scored, killed)
    assert b == _pct(killed / scored)
    # the reruns are exactly the survivors
    assert sum(len(runs[x]["mutants"]) for x in afters) == count(befores, "survived")
    total = killed + count(afters, "killed") + count(afters, "timeout")
    # the reruns' survivors are each judged equivalent in docs/mutation.md (its C++ survivors tables)
    equivalent = count(afters, "survived") + count(afters, "equivalent")
    assert after_ke == f"{total} / {equivalent}" and a == _pct(total / scored)
    assert without == "100 %" and total + equivalent == scored


def test_the_test_command_reruns_the_known_killed_mutants():
    """Row 9b.4: the test command reruns known-killed mutants and fails if one survives (the wiring;
    the verdicts are the command's): the C++ pass with --require-killed over the recorded runs'
    killed mutants, the Python pass with the known-killed list, whose size the doc states."""
    script = (ROOT / "tools" / "test.sh").read_text()
    cpp = re.search(r"tools/mutate_cpp\.py (.+?)(?<!\\)\n", script, flags=re.S)
    assert cpp and "--require-killed" in cpp.group(1) and "--rerun-status killed" in cpp.group(1)
    assert "--sample 3" in cpp.group(1)
    py = re.search(r"tools/mutate_python\.py (.+?)(?<!\\)\n", script, flags=re.S)
    assert py and "--known-killed tools/mutation_known_killed.json" in py.group(1) and "--sample 5" in py.group(1)
    assert len(json.loads((ROOT / "tools" / "mutation_known_killed.json").read_text())) == 12

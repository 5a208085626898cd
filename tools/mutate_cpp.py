#!/usr/bin/env python3
"""Mutation testing of tblad's C++ physics sources (Python standard library only).

Plants one operator mutation at a time in a source of the core (cpp/src/*.cpp), builds the test
executables with it and runs the C++ tests: a mutant is *killed* when a test fails, *survived*
when they all pass. The report says which tests catch which wrong physics, and which code no test
looks at.

Mutations (token level, on the source with its comments, string and character literals and
preprocessor lines blanked out; binary operators only where written with a space on each side,
the project's style, so that templates, pointers, references and stream operators are left alone):

    a + b <-> a - b      a * b <-> a / b      += <-> -=     *= <-> /=     -x -> x
    a < b <-> a <= b     a > b <-> a >= b     == <-> !=     && <-> ||
    numbers: an integer n -> n + 1, a floating constant x -> x / 2 (0.0 -> 1.0)
    (a number directly inside <...> is a template argument, one alone inside [...] an index or an
    array size: both left alone)

The source tree is never written. The reference build (--build-dir, by default
build/mutcpp/build, configured and built here when missing: Release, no Python module, no
benchmarks) is made from a snapshot of the C++ sources at a commit (--rev, HEAD; --worktree for
the working tree) in build/mutcpp/src, brought up to date at the start of each run: the report
names the commit it tested, and edits of the working tree during a run change nothing. Another
build (--build-dir build/py --no-build) is used as it is, with its own sources. For each mutant
the script writes the mutated copy of the file into a scratch folder (--work-dir,
build/mutcpp/mutants), compiles it with that file's own command (from the build's compile
database), puts the object into a copy of libtblad_core.a, relinks there the test executables
that it runs, with their own link commands, and runs them with the ctest entries' own arguments,
in order of their usual duration, --jobs at a time, stopping at the first failure; the folder is
removed afterwards (try/finally, also on Ctrl-C or SIGTERM). Neither the sources nor the
reference build change.

Statuses: killed (a test failed or crashed), timeout (a test ran past its limit: counted as
detected), survived (every test passed), equivalent (the mutated object file is byte-for-byte the
unmutated one: the compiler folded the change away, nothing to test), build-failed (the mutant
does not compile or link). Score = (killed + timeout) / (all - build-failed - equivalent).

    python3 tools/mutate_cpp.py --list                              # the sites per file
    python3 tools/mutate_cpp.py --sample 50 --seed 1 --label before # writes docs/mutation.{md,json}
    python3 tools/mutate_cpp.py --rerun before --label after        # a run's survivors again
    python3 tools/mutate_cpp.py --sample 60 --seed 1 --skip before --label more  # the 10 a larger draw adds
    python3 tools/mutate_cpp.py --build-dir build/py --no-build --rerun before,after --rerun-status killed \\
        --files cpp/src/analytic.cpp --sample 3 --seed 1 --no-report --require-killed
                                                 # the test command's sample: 3 mutants known killed
"""
import argparse
import datetime
import io
import json
import os
import random
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tarfile
import threading
import time
from dataclasses import dataclass, asdict

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_FILES = [
    "cpp/src/newmark.cpp", "cpp/src/bridge.cpp", "cpp/src/track.cpp", "cpp/src/vehicle.cpp",
    "cpp/src/contact_hertz_creep.cpp", "cpp/src/contact_corresponding.cpp",
    "cpp/src/analytic.cpp", "cpp/src/modal_bridge.cpp",
]
STATUSES = ("killed", "timeout", "survived", "equivalent", "build-failed")


# ----------------------------------------------------------------------------------- the sites

def mask(text):
    """The text with comments, string and character literals and preprocessor lines replaced by
    spaces (newlines kept), so that offsets and line numbers stay those of the source."""
    out = list(text)
    n = len(text)
    i = 0
    line_start = True

    def blank(a, b):
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    while i < n:
        c = text[i]
        if line_start and c == "#":
            j = i
            while j < n and not (text[j] == "\n" and text[j - 1] != "\\"):
                j += 1
            blank(i, j)
            i = j
            continue
        if c == "\n":
            line_start = True
            i += 1
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            blank(i, j)
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            k = text.find("(", i + 2)
            delim = text[i + 2:k]
            j = text.find(")" + delim + '"', k)
            j = n if j < 0 else j + len(delim) + 2
            blank(i, j)
            i = j
        elif c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum())):
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            blank(i, j + 1)
            i = j + 1
        else:
            i += 1
    return "".join(out)


@dataclass
class Site:
    file: str       # relative to the repository
    line: int
    col: int        # 1-based
    offset: int
    orig: str
    repl: str
    kind: str
    snippet: str = ""

    @property
    def ident(self):
        return f"{self.file}:{self.line}:{self.col}:{self.orig}->{self.repl}"


_SPACED = [  # (regex on the masked text with the operator in group 1, replacement, kind)
    (r"(?<=\s)(\+)(?=\s)", "-", "arith"), (r"(?<=\s)(-)(?=\s)", "+", "arith"),
    (r"(?<=\s)(\*)(?=\s)", "/", "arith"), (r"(?<=\s)(/)(?=\s)", "*", "arith"),
    (r"(?<=\s)(\+=)(?=\s)", "-=", "arith"), (r"(?<=\s)(-=)(?=\s)", "+=", "arith"),
    (r"(?<=\s)(\*=)(?=\s)", "/=", "arith"), (r"(?<=\s)(/=)(?=\s)", "*=", "arith"),
    (r"(?<=\s)(<)(?=\s)", "<=", "relational"), (r"(?<=\s)(<=)(?=\s)", "<", "relational"),
    (r"(?<=\s)(>)(?=\s)", ">=", "relational"), (r"(?<=\s)(>=)(?=\s)", ">", "relational"),
    (r"(?<=\s)(==)(?=\s)", "!=", "equality"), (r"(?<=\s)(!=)(?=\s)", "==", "equality"),
    (r"(?<=\s)(&&)(?=\s)", "||", "logical"), (r"(?<=\s)(\|\|)(?=\s)", "&&", "logical"),
]
_NUMBER = re.compile(r"(?<![\w.])((?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)([fFlLuU]*)(?![\w.'])")
_UNARY_MINUS = re.compile(r"-(?=[A-Za-z_(\d.])")
_UNARY_BEFORE = set("(,=?:[{+-*/<>!&|")  # a minus after one of these is unary


def _prev_nonspace(m, i):
    i -= 1
    while i >= 0 and m[i].isspace():
        i -= 1
    return m[i] if i >= 0 else ""


def _next_nonspace(m, i):
    while i < len(m) and m[i].isspace():
        i += 1
    return m[i] if i < len(m) else ""


def _joins_strings(text, i):
    """Whether the + at i stands beside a string literal or std::to_string (a message)."""
    j = i - 1
    while j >= 0 and text[j].isspace():
        j -= 1
    k = i + 1
    while k < len(text) and text[k].isspace():
        k += 1
    return (j >= 0 and text[j] == '"') or text.startswith('"', k) or text.startswith("std::to_string", k)


def _mutate_number(lit):
    if re.fullmatch(r"\d+", lit):
        return str(int(lit) + 1)
    v = float(lit)
    return "1.0" if v == 0 else repr(v / 2)


def find_sites(rel, text):
    m = mask(text)
    sites = []
    for rx, repl, kind in _SPACED:
        for mt in re.finditer(rx, m):
            if mt.group(1) == "+" and _joins_strings(text, mt.start(1)):
                continue  # string concatenation: "-" would not compile
            sites.append((mt.start(1), mt.group(1), repl, kind))
    for mt in _NUMBER.finditer(m):
        lit = mt.group(1)
        before, after = _prev_nonspace(m, mt.start()), _next_nonspace(m, mt.end())
        if before == "<" or after == ">":
            continue  # a template argument
        if before == "[" and after == "]":
            continue  # a subscript or an array size: an index, not a constant

        sites.append((mt.start(1), lit, _mutate_number(lit), "number"))
    for mt in _UNARY_MINUS.finditer(m):
        i = mt.start()
        before = m[i - 1] if i > 0 else ""
        if before.isalnum() or before in "_)].-+":
            continue  # binary, an exponent (1e-9), -- or ->
        prev = _prev_nonspace(m, i)
        word = re.search(r"(\w+)\s*$", m[max(0, i - 16):i])
        if prev in _UNARY_BEFORE or (word and word.group(1) == "return"):
            sites.append((i, "-", "", "negation"))
    lines = text.split("\n")
    starts = [0]
    for ln in lines:
        starts.append(starts[-1] + len(ln) + 1)
    out = []
    import bisect
    for off, orig, repl, kind in sorted(set(sites)):
        line = bisect.bisect_right(starts, off)
        col = off - starts[line - 1] + 1
        out.append(Site(rel, line, col, off, orig, repl, kind, lines[line - 1].strip()[:100]))
    return out


def apply(text, site):
    assert text[site.offset:site.offset + len(site.orig)] == site.orig, site.ident
    return text[:site.offset] + site.repl + text[site.offset + len(site.orig):]


# ------------------------------------------------------------------------- the reference build

def _cache(build_dir):
    vals = {}
    with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
        for ln in f:
            mt = re.match(r"([A-Za-z_0-9]+):[A-Z]+=(.*)$", ln.strip())
            if mt:
                vals[mt.group(1)] = mt.group(2)
    return vals


SNAPSHOT_PATHS = ("CMakeLists.txt", "pyproject.toml", "cpp", "tests/cpp")


def sync_snapshot(dest, rev):
    """Makes `dest` a copy of what the C++ build reads (CMakeLists.txt, pyproject.toml, cpp/,
    tests/cpp/) at git revision `rev`, or of the working tree when rev is None: changed files
    written (with a new time stamp, so that the build sees them), files gone removed, the others
    left as they are (an incremental build). Returns the number of files written."""
    wanted = {}
    if rev is None:
        for top in SNAPSHOT_PATHS:
            path = os.path.join(ROOT, top)
            walk = [(ROOT, [], [top])] if os.path.isfile(path) else os.walk(path)
            for d, _, fs in walk:
                for f in fs:
                    full = os.path.join(d, f)
                    wanted[os.path.relpath(full, ROOT)] = open(full, "rb").read()
    else:
        tar = subprocess.run(["git", "-C", ROOT, "archive", "--format=tar", rev, *SNAPSHOT_PATHS],
                             check=True, stdout=subprocess.PIPE).stdout
        with tarfile.open(fileobj=io.BytesIO(tar)) as tf:
            for mem in tf.getmembers():
                if mem.isfile():
                    wanted[os.path.normpath(mem.name)] = tf.extractfile(mem).read()
    changed = 0
    for rel, data in sorted(wanted.items()):
        dst = os.path.join(dest, rel)
        if not os.path.exists(dst) or open(dst, "rb").read() != data:
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            with open(dst, "wb") as f:
                f.write(data)
            changed += 1
    for d, _, fs in os.walk(dest):
        for f in fs:
            if os.path.relpath(os.path.join(d, f), dest) not in wanted:
                os.remove(os.path.join(d, f))
    return changed


class Reference:
    def __init__(self, build_dir, snapshot, rev, configure, build, jobs):
        self.dir = os.path.abspath(build_dir)
        if not os.path.exists(os.path.join(self.dir, "CMakeCache.txt")):
            if not configure:
                sys.exit(f"mutate_cpp: {build_dir} is not a configured build")
            n = sync_snapshot(snapshot, rev)
            print(f"mutate_cpp: the sources at {rev or 'the working tree'} copied to "
                  f"{os.path.relpath(snapshot, ROOT)} ({n} files); configuring {build_dir}", flush=True)
            subprocess.run(["cmake", "-S", snapshot, "-B", self.dir, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                            "-DTBLAD_BUILD_PYTHON=OFF", "-DTBLAD_BUILD_BENCH=OFF"], check=True,
                           stdout=subprocess.DEVNULL)
        elif build and os.path.realpath(_cache(self.dir).get("CMAKE_HOME_DIRECTORY", "")) == os.path.realpath(snapshot):
            n = sync_snapshot(snapshot, rev)
            print(f"mutate_cpp: {os.path.relpath(snapshot, ROOT)} brought to {rev or 'the working tree'} "
                  f"({n} files written)", flush=True)
        cache = _cache(self.dir)
        self.source = os.path.realpath(cache["CMAKE_HOME_DIRECTORY"])
        if cache.get("CMAKE_GENERATOR") != "Ninja":
            sys.exit(f"mutate_cpp: {build_dir} must use the Ninja generator")
        self.ninja = cache.get("CMAKE_MAKE_PROGRAM", "")
        if not os.path.exists(self.ninja):  # e.g. the build environment of a pip install, gone
            self.ninja = shutil.which("ninja") or "ninja"
        self.ar = cache.get("CMAKE_AR") or "ar"
        if build:
            t = time.time()
            print(f"mutate_cpp: building {build_dir} (unmutated)", flush=True)
            r = subprocess.run(["cmake", "--build", self.dir, "-j", str(jobs)], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
            if r.returncode:
                sys.exit("mutate_cpp: the reference build failed:\n" + r.stdout[-3000:])
            print(f"mutate_cpp: reference build up to date ({time.time() - t:.0f} s)", flush=True)
        comp = json.loads(subprocess.run([self.ninja, "-C", self.dir, "-t", "compdb"], check=True,
                                         stdout=subprocess.PIPE, text=True).stdout)
        self.compile = {}
        for e in comp:
            if "tblad_core.dir" in e.get("output", ""):
                self.compile[os.path.realpath(e["file"])] = e
        shown = subprocess.run(["ctest", "--test-dir", self.dir, "--show-only=json-v1"], check=True,
                               stdout=subprocess.PIPE, text=True).stdout
        self.tests = []
        for t in json.loads(shown)["tests"]:
            props = {p["name"]: p["value"] for p in t.get("properties", [])}
            self.tests.append({"name": t["name"], "command": t["command"],
                               "cwd": props.get("WORKING_DIRECTORY", self.dir),
                               "skip_code": props.get("SKIP_RETURN_CODE")})
        self._links = {}

    def link_command(self, exe):
        """The reference's link command of executable `exe` (a path in the build) as a list."""
        rel = os.path.relpath(exe, self.dir)
        if rel not in self._links:
            cmds = subprocess.run([self.ninja, "-C", self.dir, "-t", "commands", rel], check=True,
                                  stdout=subprocess.PIPE, text=True).stdout.strip().split("\n")
            last = cmds[-1]
            parts = [p.strip() for p in last.split("&&") if p.strip() not in ("", ":")]
            link = [p for p in parts if " -o " in f" {p} "]
            if len(link) != 1:
                raise RuntimeError(f"cannot read the link command of {rel}: {last}")
            self._links[rel] = shlex.split(link[0])
        return list(self._links[rel])

    def durations(self):
        """Seconds per ctest entry from ctest's own record of earlier runs, where there is one."""
        path = os.path.join(self.dir, "Testing", "Temporary", "CTestCostData.txt")
        d = {}
        if os.path.exists(path):
            for ln in open(path):
                if ln.startswith("---"):
                    break
                f = ln.split()
                if len(f) == 3:
                    d[f[0]] = float(f[2])
        return d


# ------------------------------------------------------------------------------ one mutant

class Interrupted(Exception):
    pass


def _compile(ref, src_abs, mutated_src, obj):
    e = ref.compile[src_abs]
    args = shlex.split(e["command"])
    out, skip = [args[0], "-iquote", os.path.dirname(src_abs)], False
    for k, a in enumerate(args[1:], 1):
        if skip:
            skip = False
            continue
        if a in ("-MD", "-MMD"):
            continue
        if a in ("-MT", "-MF", "-MQ"):
            skip = True
            continue
        if a == "-o":
            out += ["-o", obj]
            skip = True
            continue
        if os.path.realpath(os.path.join(e["directory"], a)) == src_abs:
            out.append(mutated_src)
            continue
        out.append(a)
    return subprocess.run(out, cwd=e["directory"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


class Runner:
    def __init__(self, ref, work, order, timeout, jobs, per_test_limit):
        self.ref, self.work, self.order, self.timeout, self.jobs = ref, work, order, timeout, jobs
        self.per_test_limit = per_test_limit
        self.procs = set()
        self.lock = threading.Lock()
        self.abort = threading.Event()  # set on Ctrl-C / SIGTERM: no test starts after it

    def kill_all(self):
        with self.lock:
            for p in list(self.procs):
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass

    def run(self, site, texts, reference_objects):
        src_abs = os.path.realpath(os.path.join(self.ref.source, site.file))
        base = os.path.basename(src_abs)
        if os.path.exists(self.work):
            shutil.rmtree(self.work)
        os.makedirs(self.work)
        t0 = time.time()
        text = texts[site.file]
        mutated = os.path.join(self.work, base)
        with open(mutated, "w") as f:
            f.write(apply(text, site))
        obj = os.path.join(self.work, base + ".o")
        r = _compile(self.ref, src_abs, mutated, obj)
        if r.returncode:
            err = next((ln for ln in r.stdout.splitlines() if "error" in ln), r.stdout.strip()[-200:])
            return "build-failed", err.replace(self.work + "/", "").replace(self.ref.source + "/", "")[:200], time.time() - t0
        if open(obj, "rb").read() == reference_objects[src_abs]:
            return "equivalent", "identical object code", time.time() - t0
        lib_ref = [a for a in self.ref.link_command(self._exe(self.order[0]))
                   if a.endswith("libtblad_core.a")][0]
        lib = os.path.join(self.work, "libtblad_core.a")
        shutil.copy(os.path.join(self.ref.dir, lib_ref), lib)
        subprocess.run([self.ref.ar, "r", lib, obj], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        subprocess.run([self.ref.ar, "s", lib], check=True)
        return self._tests(lib, lib_ref, t0)

    def _exe(self, test):
        return os.path.join(self.ref.dir, test["command"][0]) if not os.path.isabs(test["command"][0]) \
            else test["command"][0]

    def _link(self, exe, lib, lib_ref, linked, link_locks):
        with link_locks.setdefault(exe, threading.Lock()):
            if exe in linked:
                return linked[exe]
            cmd = self.ref.link_command(exe)
            out = os.path.join(self.work, os.path.basename(exe))
            k = cmd.index("-o")
            cmd[k + 1] = out
            cmd = [lib if a == lib_ref else a for a in cmd]
            r = subprocess.run(cmd, cwd=self.ref.dir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            linked[exe] = out if r.returncode == 0 else None
            if r.returncode:
                linked[exe + ":err"] = r.stdout.strip()[-200:]
            return linked[exe]

    def _tests(self, lib, lib_ref, t0):
        queue = list(self.order)
        linked, link_locks = {}, {}
        outcome = {"status": "survived", "detail": ""}
        stop = threading.Event()
        deadline = t0 + self.timeout
        qlock = threading.Lock()

        def worker():
            while not (stop.is_set() or self.abort.is_set()):
                with qlock:
                    if not queue:
                        return
                    test = queue.pop(0)
                exe = self._exe(test)
                out = self._link(exe, lib, lib_ref, linked, link_locks)
                if out is None:
                    with qlock:
                        outcome.update(status="build-failed", detail="link: " + linked.get(exe + ":err", ""))
                    stop.set()
                    return
                limit = min(self.per_test_limit(test["name"]), max(1.0, deadline - time.time()))
                log = os.path.join(self.work, test["name"] + ".log")
                with open(log, "w") as lf:
                    with self.lock:
                        if self.abort.is_set():
                            return
                        p = subprocess.Popen([out] + test["command"][1:], cwd=test["cwd"], stdout=lf,
                                             stderr=subprocess.STDOUT, start_new_session=True)
                        self.procs.add(p)
                    try:
                        rc = p.wait(timeout=limit)
                    except subprocess.TimeoutExpired:
                        os.killpg(p.pid, signal.SIGKILL)
                        p.wait()
                        rc = None
                    finally:
                        with self.lock:
                            self.procs.discard(p)
                if stop.is_set() or self.abort.is_set():
                    return
                if rc is None:
                    with qlock:
                        if outcome["status"] == "survived":
                            outcome.update(status="timeout", detail=f"{test['name']} past {limit:.0f} s")
                    if time.time() >= deadline:
                        stop.set()
                    continue
                if rc != 0:
                    first = ""
                    for ln in open(log, errors="replace"):
                        if "ERROR:" in ln or "FATAL" in ln or "runtime error" in ln:
                            first = ln.strip()
                            break
                    if rc == test.get("skip_code"):
                        first = "skipped (exit code %d)" % rc
                    elif rc < 0:
                        first = f"signal {-rc}" + (f"; {first}" if first else "")
                    first = first.replace(self.ref.source + "/", "").replace(ROOT + "/", "")
                    with qlock:
                        outcome.update(status="killed", detail=f"{test['name']}: {first}"[:240])
                    stop.set()
                    self.kill_all()
                    return

        threads = [threading.Thread(target=worker, daemon=True) for _ in range(self.jobs)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        return outcome["status"], outcome["detail"], time.time() - t0


# ------------------------------------------------------------------------------------ reports

def _score(counts):
    valid = sum(counts.values()) - counts.get("build-failed", 0) - counts.get("equivalent", 0)
    detected = counts.get("killed", 0) + counts.get("timeout", 0)
    return detected, valid, (100.0 * detected / valid if valid else float("nan"))


def write_reports(run, md_path, json_path):
    data = {"runs": {}}
    if os.path.exists(json_path):
        with open(json_path) as f:
            data = json.load(f)
    data["runs"][run["label"]] = run
    with open(json_path, "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")
    begin, end = f"<!-- mutate_cpp {run['label']}: begin -->", f"<!-- mutate_cpp {run['label']}: end -->"
    c = run["counts"]
    detected, valid, score = _score(c)
    lines = [begin,
             f"Run `{run['label']}` ({run['date']}, {run.get('source', '')}, {run['command']}): "
             f"{len(run['mutants'])} mutants "
             f"of {run['sites_total']} sites in {', '.join(os.path.basename(f) for f in run['files'])}; "
             + ", ".join(f"{c.get(s, 0)} {s}" for s in STATUSES)
             + f"; score {detected}/{valid} = {score:.1f} % ({run['seconds'] / 60:.0f} min).", "",
             "| # | status | where | mutation | code | detail |", "|---|---|---|---|---|---|"]
    for k, m in enumerate(run["mutants"], 1):
        code = m["snippet"].replace("|", "\\|")
        mut = f"`{m['orig']}` → `{m['repl']}`" if m["repl"] else f"`{m['orig']}` removed"
        mut = mut.replace("|", "\\|")
        det = m["detail"].replace("|", "\\|")
        lines.append(f"| {k} | {m['status']} | {os.path.basename(m['file'])}:{m['line']} | {mut} | "
                     f"`{code}` | {det} |")
    lines.append(end)
    block = "\n".join(lines)
    text = open(md_path).read() if os.path.exists(md_path) else "# Mutation testing\n"
    if begin in text and end in text:
        text = text[:text.index(begin)] + block + text[text.index(end) + len(end):]
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    with open(md_path, "w") as f:
        f.write(text)


# --------------------------------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--files", nargs="+", default=DEFAULT_FILES, help="sources to mutate (cpp/src/*.cpp)")
    ap.add_argument("--sample", type=int, default=0, help="mutate N sites drawn at random (0: all)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the sample")
    ap.add_argument("--min-per-file", type=int, default=0,
                    help="draw at least this many of the sample from each file (default 0: uniform)")
    ap.add_argument("--rerun", metavar="LABEL[,LABEL]",
                    help="the mutants of the recorded runs (with --rerun-status) again, of --files")
    ap.add_argument("--rerun-status", default="survived", choices=STATUSES,
                    help="which of them (default survived; killed: a sample the tests are known to kill)")
    ap.add_argument("--skip", metavar="LABEL[,LABEL]",
                    help="with --sample: leave out the mutants recorded in these runs (a larger draw of the "
                         "same seed over the same sources then tests only the mutants it adds; --dry-run shows "
                         "whether it holds the recorded ones)")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds of tests per mutant (default 300)")
    ap.add_argument("--test-factor", type=float, default=5.0,
                    help="a test times out past this many times its usual duration + 10 s (default 5)")
    ap.add_argument("--tests", default="", help="run only the ctest entries matching this regex")
    ap.add_argument("--exclude", default="", help="leave out the ctest entries matching this regex")
    ap.add_argument("--build-dir", default="build/mutcpp/build",
                    help="the reference build (default build/mutcpp/build, made from the snapshot)")
    ap.add_argument("--snapshot-dir", default="build/mutcpp/src",
                    help="copy of the C++ sources the default reference build is made from")
    ap.add_argument("--rev", default="HEAD", help="the git revision copied there (default HEAD)")
    ap.add_argument("--worktree", action="store_true",
                    help="copy the working tree instead, uncommitted edits included")
    ap.add_argument("--no-build", action="store_true",
                    help="use the reference build as it is (no build, no baseline run of its tests)")
    ap.add_argument("--no-baseline", action="store_true", help="skip the run of the unmutated tests")
    ap.add_argument("--work-dir", default="build/mutcpp/mutants",
                    help="scratch folder of the mutant being tested (removed afterwards)")
    ap.add_argument("--jobs", type=int, default=2, help="tests at once and build jobs (default 2)")
    ap.add_argument("--label", default="latest", help="name of the run in the reports")
    ap.add_argument("--report", default="docs/mutation.md", help="markdown report (a section per label)")
    ap.add_argument("--json", default=None, help="JSON report (default: beside the markdown, .json)")
    ap.add_argument("--no-report", action="store_true", help="print only, write no report")
    ap.add_argument("--require-killed", action="store_true",
                    help="exit 1 when a mutant survived (the test command's sample: all are killable)")
    ap.add_argument("--list", action="store_true", help="print the number of sites per file and exit")
    ap.add_argument("--dry-run", action="store_true", help="print the sampled mutants and exit")
    a = ap.parse_args(argv)
    os.chdir(ROOT)
    json_path = a.json or os.path.splitext(a.report)[0] + ".json"

    files = [os.path.relpath(os.path.abspath(f), ROOT) for f in a.files]
    for f in files:
        if not (f.startswith("cpp/src/") and f.endswith(".cpp")):
            sys.exit(f"mutate_cpp: {f}: only the core's sources cpp/src/*.cpp can be mutated")
    ref = None
    if not (a.list or a.dry_run):
        rev = None if a.worktree else subprocess.run(["git", "-C", ROOT, "rev-parse", a.rev], check=True,
                                                     stdout=subprocess.PIPE, text=True).stdout.strip()
        ref = Reference(a.build_dir, os.path.abspath(a.snapshot_dir), rev, configure=not a.no_build,
                        build=not a.no_build, jobs=a.jobs)
    # the sites of the sources the reference build was made from (the snapshot, or the build's own
    # source folder), read once: an edit of the working tree during the run changes nothing here
    source = ref.source if ref else ROOT
    texts = {f: open(os.path.join(source, f)).read() for f in files}
    sites = []
    for f in files:
        sites += find_sites(f, texts[f])
    if a.list:
        for f in files:
            ss = [s for s in sites if s.file == f]
            kinds = {}
            for s in ss:
                kinds[s.kind] = kinds.get(s.kind, 0) + 1
            print(f"{f}: {len(ss)} sites ({', '.join(f'{k} {v}' for k, v in sorted(kinds.items()))})")
        print(f"total {len(sites)}")
        return 0
    if a.rerun:
        # the mutants of a recorded run with the given status, found again by their line's text and
        # column (the line number may have moved); one whose line changed is left out, with a note
        runs = json.load(open(json_path))["runs"]
        chosen = []
        for m in [m for label in a.rerun.split(",") for m in runs[label]["mutants"]]:
            if m["status"] != a.rerun_status or m["file"] not in files:
                continue
            same = [s for s in sites if s.file == m["file"] and s.orig == m["orig"] and s.repl == m["repl"]
                    and s.col == m["col"] and s.snippet == m["snippet"]]
            if not same:
                print(f"mutate_cpp: {m['file']}:{m['line']} ({m['orig']} -> {m['repl']}) of run {a.rerun}: "
                      "the line changed, left out")
                continue
            site = min(same, key=lambda s: abs(s.line - m["line"]))
            if site not in chosen:
                chosen.append(site)
        if a.sample and len(chosen) > a.sample:
            chosen = sorted(random.Random(a.seed).sample(chosen, a.sample), key=lambda s: (s.file, s.offset))
        how = f"the {a.rerun_status} mutants of `{a.rerun}`" + (f", {a.sample} drawn with seed {a.seed}"
                                                                  if a.sample else "")
    elif a.sample:
        rng = random.Random(a.seed)
        chosen = []
        if a.min_per_file:
            for f in files:
                ss = [s for s in sites if s.file == f]
                chosen += rng.sample(ss, min(a.min_per_file, len(ss)))
        rest = [s for s in sites if s not in chosen]
        chosen += rng.sample(rest, max(0, min(a.sample - len(chosen), len(rest))))
        chosen.sort(key=lambda s: (s.file, s.offset))
        how = f"--sample {a.sample} --seed {a.seed}" + (f" --min-per-file {a.min_per_file}" if a.min_per_file else "")
        if a.skip:
            # the draw's mutants already recorded under those labels (found by file, change, column and
            # line text, as --rerun finds them) are left out: the rest are what the larger draw adds
            runs = json.load(open(json_path))["runs"]
            done = {(m["file"], m["orig"], m["repl"], m["col"], m["snippet"])
                    for label in a.skip.split(",") for m in runs[label]["mutants"]}
            n_drawn = len(chosen)
            chosen = [s for s in chosen if (s.file, s.orig, s.repl, s.col, s.snippet) not in done]
            how += f", less the {n_drawn - len(chosen)} recorded in `{a.skip}`"
    else:
        chosen = sites
        how = "every site"
    if a.dry_run:
        for s in chosen:
            print(f"{s.ident}  [{s.kind}]  {s.snippet}")
        return 0

    tests = [t for t in ref.tests if (not a.tests or re.search(a.tests, t["name"]))
             and not (a.exclude and re.search(a.exclude, t["name"]))]
    if not tests:
        sys.exit("mutate_cpp: no ctest entry selected")
    if not a.no_build and not a.no_baseline:
        # the unmutated tests must pass; their times (ctest's cost record) order the mutants' runs
        t = time.time()
        r = subprocess.run(["ctest", "--test-dir", ref.dir, "-j", str(a.jobs)], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
        if r.returncode:
            sys.exit("mutate_cpp: the unmutated tests fail:\n" + r.stdout[-3000:])
        print(f"mutate_cpp: unmutated tests pass ({time.time() - t:.0f} s)", flush=True)
    dur = ref.durations()
    tests.sort(key=lambda t: dur.get(t["name"], 1e9))
    work = os.path.abspath(a.work_dir)

    # the unmutated objects, compiled the way the mutants are (the equivalence check compares them)
    reference_objects = {}
    for f in sorted({s.file for s in chosen}):
        src = os.path.realpath(os.path.join(ref.source, f))
        if src not in ref.compile:
            sys.exit(f"mutate_cpp: {f} is not a source of tblad_core in {a.build_dir}")
        os.makedirs(work, exist_ok=True)
        obj = os.path.join(work, os.path.basename(src) + ".o")
        copy = os.path.join(work, os.path.basename(src))
        with open(copy, "w") as fh:
            fh.write(texts[f])
        r = _compile(ref, src, copy, obj)
        if r.returncode:
            sys.exit(f"mutate_cpp: the unmutated {f} does not compile:\n{r.stdout[-2000:]}")
        reference_objects[src] = open(obj, "rb").read()
    shutil.rmtree(work, ignore_errors=True)

    def per_test_limit(name):
        return a.test_factor * dur.get(name, 60.0) + 10.0

    runner = Runner(ref, work, tests, a.timeout, a.jobs, per_test_limit)

    def on_term(signum, frame):
        raise Interrupted()

    old_term = signal.signal(signal.SIGTERM, on_term)
    results, t_start = [], time.time()
    print(f"mutate_cpp: {len(chosen)} mutants ({how}) of {len(sites)} sites; tests: "
          + " ".join(t["name"] for t in tests), flush=True)
    interrupted = False
    try:
        for k, s in enumerate(chosen, 1):
            status, detail, sec = runner.run(s, texts, reference_objects)
            results.append(dict(asdict(s), status=status, detail=detail, seconds=round(sec, 1)))
            print(f"[{k}/{len(chosen)}] {status:12s} {s.ident}  ({sec:.0f} s)  {detail}", flush=True)
    except (KeyboardInterrupt, Interrupted):
        interrupted = True
        print("mutate_cpp: interrupted; the sources were never written", flush=True)
    finally:
        runner.abort.set()
        runner.kill_all()
        shutil.rmtree(work, ignore_errors=True)
        signal.signal(signal.SIGTERM, old_term)
    counts = {st: sum(1 for m in results if m["status"] == st) for st in STATUSES}
    detected, valid, score = _score(counts)
    print("mutate_cpp: " + ", ".join(f"{counts[st]} {st}" for st in STATUSES)
          + f"; score {detected}/{valid} = {score:.1f} %  ({time.time() - t_start:.0f} s)")
    for m in results:
        if m["status"] == "survived":
            print(f"  survived: {m['file']}:{m['line']}: {m['orig']} -> {m['repl'] or '(removed)'}   {m['snippet']}")
    if interrupted:
        return 130
    if not a.no_report:
        cmd = "python3 tools/mutate_cpp.py " + " ".join(shlex.quote(x) for x in (argv if argv is not None else sys.argv[1:]))
        src_desc = (("the working tree" if a.worktree else f"commit {rev[:10]}") if ref.source == os.path.realpath(
            os.path.abspath(a.snapshot_dir)) else f"the sources of {a.build_dir}")
        run = {"label": a.label, "date": datetime.date.today().isoformat(), "command": f"`{cmd}`",
               "source": src_desc,
               "how": how, "files": files, "sites_total": len(sites), "tests": [t["name"] for t in tests],
               "counts": counts, "score_percent": round(score, 1), "seconds": round(time.time() - t_start),
               "mutants": results}
        write_reports(run, a.report, json_path)
        print(f"mutate_cpp: wrote {a.report} and {json_path}")
    if a.require_killed and counts["survived"]:
        print("mutate_cpp: a mutant the tests are known to kill survived", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

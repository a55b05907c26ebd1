"""Shared helpers for the evaluation commands: run `dfg run`, parse its metrics table and trace."""
import json
import os
import re
import statistics
import subprocess
import sys
import time

try:  # Debian's python3-matplotlib, also when python3 is another interpreter (pyenv)
    import matplotlib  # noqa: F401
except ImportError:
    sys.path.append("/usr/lib/python3/dist-packages")

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DFG = os.environ.get("DFG_BIN", os.path.join(REPO, "build", "bin", "dfg"))
OUT = os.path.join(REPO, "docs")  # the report and its plots
TABLES = os.path.join(REPO, "tools", "eval", "results")  # tables the report includes
WORK = os.environ.get("DFG_EVAL_WORK", "/tmp/dfg_eval")
os.makedirs(WORK, exist_ok=True)
os.makedirs(OUT, exist_ok=True)
os.makedirs(TABLES, exist_ok=True)


class Progress:
    """A one-line progress bar on stderr."""

    def __init__(self, total, title):
        self.total, self.title, self.done, self.t0 = total, title, 0, time.time()
        self.show("")

    def show(self, what):
        n = 30
        k = int(n * self.done / max(1, self.total))
        el = time.time() - self.t0
        sys.stderr.write(f"\r{self.title} [{'#' * k}{'.' * (n - k)}] {self.done}/{self.total} "
                         f"{el:5.0f} s {what[:40]:40s}")
        sys.stderr.flush()

    def step(self, what=""):
        self.done += 1
        self.show(what)
        if self.done >= self.total:
            sys.stderr.write("\n")


def write_result(name, table, data):
    """Writes an experiment's table (Markdown, included by the report) and its numbers (JSON, read
    by variants.py) as tools/eval/results/<name>.md and .json, and prints the table."""
    with open(os.path.join(TABLES, f"{name}.md"), "w") as f:
        f.write(table.rstrip("\n") + "\n")
    with open(os.path.join(TABLES, f"{name}.json"), "w") as f:
        json.dump(data, f, indent=1)
    print(table)


def run_dfg(graph, sets=(), trace=None, clock=None, workers=None, duration=None, log=None, extra=()):
    """Runs one graph (`extra`: more dfg run arguments); returns (stdout+stderr text, wall seconds)."""
    cmd = [DFG, "run", graph] + list(extra)
    for s in sets:
        cmd += ["--set", s]
    if trace:
        cmd += ["--trace", trace]
    if clock:
        cmd += ["--clock", clock]
    if workers:
        cmd += ["--workers", str(workers)]
    if duration:
        cmd += ["--duration", str(duration)]
    t0 = time.time()
    p = subprocess.run(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.time() - t0
    if log:
        with open(log, "w") as f:
            f.write(" ".join(cmd) + "\n" + p.stdout)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout[-3000:]}")
    return p.stdout, wall


_ROW = re.compile(r"^(\S+)\s+(\S+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+")


def parse_metrics(text):
    """The metrics table printed at exit: {node: {type,in,out,drops,errors,counters{}}}, run seconds."""
    nodes, cur = {}, None
    secs = None
    m = re.search(r"sources finished after ([0-9.]+) s|after ([0-9.]+) s", text)
    if m:
        secs = float(m.group(1) or m.group(2))
    started = False
    for line in text.splitlines():
        if line.startswith("node ") and " type " in line:
            started = True
            continue
        if not started:
            continue
        r = _ROW.match(line)
        if r:
            cur = r.group(1)
            nodes[cur] = dict(type=r.group(2), inp=int(r.group(3)), out=int(r.group(4)),
                              drops=int(r.group(5)), errors=int(r.group(6)), counters={})
            continue
        c = re.match(r"^\s+(\S+)\s+(\d+)\s*$", line)
        if c and cur:
            nodes[cur]["counters"][c.group(1)] = int(c.group(2))
    return nodes, secs


def load_trace(path):
    """Chrome trace: list of complete events (name node:port, ts/dur in us)."""
    with open(path) as f:
        d = json.load(f)
    ev = d["traceEvents"] if isinstance(d, dict) else d
    return [e for e in ev if e.get("ph") == "X"]


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def pct(xs, q):
    if not xs:
        return float("nan")
    s = sorted(xs)
    i = min(len(s) - 1, max(0, int(round(q * (len(s) - 1)))))
    return s[i]


def read_flight_csv(path):
    """flight_log CSV rows: (stamp_s, kind, [numbers a..c / x..z], text)."""
    rows = []
    with open(path) as f:
        next(f)
        for line in f:
            parts = line.rstrip("\n").split(",", 8)
            if len(parts) < 2:
                continue
            t, kind = float(parts[0]), parts[1]
            nums = []
            for v in parts[2:8]:
                try:
                    nums.append(float(v))
                except ValueError:
                    nums.append(float("nan"))
            rows.append((t, kind, nums, parts[8] if len(parts) > 8 else ""))
    return rows

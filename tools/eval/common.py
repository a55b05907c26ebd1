"""Shared helpers for the evaluation commands: run `dfg run`, read its metrics JSON, trace and
flight log, write the results.  Importing it does nothing but define these (the folders are made
when something is written into them)."""
import concurrent.futures
import dataclasses
import importlib.util
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

# Debian's python3-matplotlib, -numpy and -zstandard also when python3 is another interpreter
# (pyenv's): its own packages first, Debian's after them.
if not all(importlib.util.find_spec(m) for m in ("matplotlib", "numpy", "zstandard")):
    sys.path.append("/usr/lib/python3/dist-packages")

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DFG = os.environ.get("DFG_BIN", os.path.join(REPO, "build", "bin", "dfg"))
OUT = os.path.join(REPO, "docs")  # the report and its plots
TABLES = os.path.join(REPO, "tools", "eval", "results")  # tables the report includes
WORK = os.environ.get("DFG_EVAL_WORK", "/tmp/dfg_eval")


def work(name):
    """The path of an intermediate file (trace, log, flight CSV, recording) in WORK."""
    os.makedirs(WORK, exist_ok=True)
    return os.path.join(WORK, name)


def out(name):
    """The path of a plot in docs/."""
    os.makedirs(OUT, exist_ok=True)
    return os.path.join(OUT, name)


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


def write_result(name, table, data, directory=None):
    """Writes an experiment's table (Markdown, included by the report) and its numbers (JSON, read
    by variants.py) as <directory>/<name>.md and .json (default: tools/eval/results), and prints
    the table."""
    directory = directory or TABLES
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, f"{name}.md"), "w") as f:
        f.write(table.rstrip("\n") + "\n")
    with open(os.path.join(directory, f"{name}.json"), "w") as f:
        json.dump(data, f, indent=1)
    print(table)


@dataclasses.dataclass
class NodeMetrics:
    """One node of `dfg run --metrics`; received, published and drops summed over its ports as in
    the table dfg prints at exit (drops: dropped by the queue, unmatched stamps, left at stop)."""
    id: str
    type: str
    received: int
    published: int
    drops: int
    errors: int
    callbacks: int
    counters: dict
    inputs: list  # per input: port, received, dropped, unmatched, left_at_stop, max_queued, depth, policy
    outputs: list  # per output: port, published
    observed: dict = dataclasses.field(default_factory=dict)  # Context::observe: name -> count, p50_ns, ..., max_ns


@dataclasses.dataclass
class Metrics:
    """The file `dfg run --metrics FILE` writes at exit (framework/src/executor.cpp)."""
    ok: bool
    error: str
    stop_reason: str
    wall_seconds: float
    end_time_ns: int
    nodes: dict  # node id -> NodeMetrics, in the graph's order

    def node(self, node_id):
        try:
            return self.nodes[node_id]
        except KeyError:
            raise KeyError(f"the metrics have no node '{node_id}' (nodes: {', '.join(self.nodes)})") from None


def parse_metrics(path):
    """Reads the metrics JSON of one run; a file that is not one raises ValueError naming it."""
    try:
        with open(path) as f:
            d = json.load(f)
        nodes = {}
        for n in d["nodes"]:
            ins, outs = n["inputs"], n["outputs"]
            nodes[n["id"]] = NodeMetrics(
                id=n["id"], type=n["type"], received=sum(int(p["received"]) for p in ins),
                published=sum(int(p["published"]) for p in outs),
                drops=sum(int(p["dropped"]) + int(p["unmatched"]) + int(p["left_at_stop"]) for p in ins),
                errors=int(n["errors"]), callbacks=int(n["callbacks"]),
                counters={k: int(v) for k, v in n["counters"].items()}, inputs=ins, outputs=outs,
                observed={k: {q: int(x) for q, x in v.items()} for k, v in n.get("observed", {}).items()})
        return Metrics(ok=bool(d["ok"]), error=d["error"], stop_reason=d["stop_reason"],
                       wall_seconds=float(d["wall_seconds"]), end_time_ns=int(d["end_time_ns"]),
                       nodes=nodes)
    except (json.JSONDecodeError, KeyError, TypeError, ValueError, AttributeError) as e:
        raise ValueError(f"{path}: not the metrics of a dfg run ({type(e).__name__}: {e})") from None


@dataclasses.dataclass
class Run:
    """One `dfg run`: its output (stdout and stderr), wall seconds as timed here, and metrics."""
    text: str
    wall: float
    metrics: Metrics


def metrics_path(log):
    """Where run_dfg keeps the metrics of the run that writes `log`."""
    return (log[:-len(".log")] if log.endswith(".log") else log) + ".metrics.json"


def run_dfg(graph, sets=(), trace=None, clock=None, workers=None, duration=None, log=None, extra=()):
    """Runs one graph (`extra`: more dfg run arguments) with `--metrics` next to `log`; without a
    `log`, into a temporary file of its own in WORK, removed after it is read (FlightPool runs
    several at once: a shared name let one flight read, or miss, another's metrics). Returns a Run."""
    temporary = log is None
    if temporary:
        os.makedirs(WORK, exist_ok=True)
        fd, met = tempfile.mkstemp(prefix="run.", suffix=".metrics.json", dir=WORK)
        os.close(fd)
    else:
        met = metrics_path(log)
    if os.path.exists(met):
        os.remove(met)
    cmd = [DFG, "run", graph, "--metrics", met] + list(extra)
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
    try:
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout[-3000:]}")
        return Run(text=p.stdout, wall=wall, metrics=parse_metrics(met))
    finally:
        if temporary and os.path.exists(met):
            os.remove(met)


def add_jobs_argument(ap):
    """--jobs: how many flights run at once (FlightPool)."""
    ap.add_argument("--jobs", type=int, default=1,
                    help="flights run in parallel processes (default 1; up to the cores there are: a flight "
                         "is deterministic and writes files of its own, so the results do not depend on it)")


class FlightPool:
    """Runs independent flights (run_dfg calls) in up to `jobs` processes at once.  submit(key, ...)
    starts one (run_dfg's arguments); result(key) waits for it and returns its Run, or raises its
    error.  A tool submits every flight first and reads the results in its own order, so its tables
    are the same for every `jobs` (each flight is deterministic and writes files of its own)."""

    def __init__(self, jobs, run=None):
        if jobs < 1:
            raise ValueError(f"--jobs must be at least 1, not {jobs}")
        self._run = run or run_dfg
        self._pool = concurrent.futures.ThreadPoolExecutor(max_workers=jobs)  # each waits for a process
        self._futures = {}

    def submit(self, key, *args, **kwargs):
        if key in self._futures:
            raise KeyError(f"flight {key!r} submitted twice")
        self._futures[key] = self._pool.submit(self._run, *args, **kwargs)

    def result(self, key):
        return self._futures[key].result()

    def close(self):
        """Waits for every flight (after an error: lets the started ones end, starts no more)."""
        for f in self._futures.values():
            f.cancel()
        self._pool.shutdown(wait=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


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

#!/usr/bin/env python3
"""End-to-end latency: how long the drone waits for what it saw, on the wall clock.

Runs the main job's flight (look_first), its flight with the other pipelines (the thesis'
autonomous controller) and experiment 5's assisted flight, each with the
thesis' two-view chain and with the depth-filter pipeline, live (`--clock wall`, the simulator in
the same process, the default workers), one run after the other (never in parallel: the runs
would compete for the cores they measure), and reads two distributions from each run's metrics
(`dfg run --metrics`, "observed"):

  capture_to_map      (map node) from a cloud's image capture to its insertion into the map
  capture_to_command  (controller) from the capture of the newest image in the map to the first
                      command decided on that map: the pipeline, the map, the wait for the
                      controller's next check, the query

Writes tools/eval/results/latency.md (+ .json).

    python3 tools/eval/latency.py [--runs 2] [--duration 60] [--assisted-duration 30]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import names  # noqa: E402

# (label, path, mode, graph file, the run's length argument)
CONFIGS = [
    ("main job", "depth filter, visual correction", "look_first", names.MAIN, "duration"),
    ("main job's flight, dense.yaml", "depth filter", "autonomous", names.MAIN_DENSE, "duration"),
    ("main job's flight, thesis_altitude.yaml", "thesis chain", "autonomous", names.THESIS_ALTITUDE,
     "duration"),
    ("experiment 5", "thesis chain", "assisted", names.ASSISTED, "assisted_duration"),
    ("experiment 5, dense", "depth filter", "assisted", names.ASSISTED_DENSE, "assisted_duration"),
]
CAPTURE_TO_MAP = "capture_to_map"
CAPTURE_TO_COMMAND = "capture_to_command"


def observed(metrics, node, name):
    """The distribution `name` of `node` in one run's metrics; an absent one raises naming both."""
    o = metrics.node(node).observed
    if name not in o:
        raise KeyError(f"node '{node}' observed no '{name}' (it has: {', '.join(o) or 'none'})")
    return o[name]


def ms(ns):
    return ns / 1e6


def span(values):
    """'a' or 'a-b' (ms, one decimal) over the runs."""
    lo, hi = min(values), max(values)
    return f"{ms(lo):.0f}" if round(ms(lo)) == round(ms(hi)) else f"{ms(lo):.0f}-{ms(hi):.0f}"


def summarise(runs):
    """One row's figures over its runs: per distribution, the count summed and each quantile's
    range over the runs (the runs' histograms are not merged: their quantiles are reported)."""
    row = {}
    for name, node in ((CAPTURE_TO_MAP, names.MAP), (CAPTURE_TO_COMMAND, names.CONTROLLER)):
        ds = [observed(r.metrics, node, name) for r in runs]
        row[name] = {"count": sum(d["count"] for d in ds),
                     **{q: [d[q] for d in ds] for q in ("p50_ns", "p90_ns", "p99_ns", "max_ns")}}
    return row


def table(a, rows):
    lines = [f"Wall clock, the simulator in the same process, {a.runs} run(s) per row (seeds 1..{a.runs}), "
             f"{a.duration:.0f} s autonomous, {a.assisted_duration:.0f} s assisted; ms, ranges over the runs.",
             "",
             "| flight | path | controller | captures in the map | capture to map p50 / p99 | "
             "captures decided on | capture to command p50 / p99 / max |",
             "|---|---|---|---|---|---|---|"]
    for (label, path, mode, _, _), row in zip(CONFIGS, rows):
        m, c = row[CAPTURE_TO_MAP], row[CAPTURE_TO_COMMAND]
        lines.append(f"| {label} | {path} | {mode} | {m['count']} | {span(m['p50_ns'])} / {span(m['p99_ns'])} | "
                     f"{c['count']} | {span(c['p50_ns'])} / **{span(c['p99_ns'])}** / {span(c['max_ns'])} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=2, help="runs per configuration (seeds 1..runs)")
    ap.add_argument("--duration", type=float, default=60.0, help="seconds per autonomous flight")
    ap.add_argument("--assisted-duration", type=float, default=30.0, help="seconds per assisted flight")
    a = ap.parse_args()
    if a.runs < 1:
        ap.error("--runs must be at least 1")
    rows = []
    for label, path, mode, graph, length in CONFIGS:
        runs = []
        for seed in range(1, a.runs + 1):
            sys.stderr.write(f"{label} ({path}, {mode}), seed {seed}\n")
            runs.append(common.run_dfg(graph, sets=[names.param(names.SOURCE, "seed", seed)], clock="wall",
                                       duration=getattr(a, length),
                                       log=common.work(f"latency_{os.path.basename(graph)}_{seed}.log")))
        rows.append(summarise(runs))
    data = [{"flight": c[0], "path": c[1], "mode": c[2], "graph": c[3], **r} for c, r in zip(CONFIGS, rows)]
    common.write_result("latency", table(a, rows), {"runs": a.runs, "duration": a.duration,
                                                    "assisted_duration": a.assisted_duration, "rows": data})


if __name__ == "__main__":
    main()

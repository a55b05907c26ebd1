#!/usr/bin/env python3
"""Experiment 1 (thesis 6.4.1, figures 6.6/6.7): per-stage time of one key-image cycle.

Runs graphs/thesis.yaml on the wall clock (real time, 640x360 at 10 fps, B_min 0.2 m) with one
and with two worker threads, takes every callback's duration from the Chrome trace and reports
median and p90 per stage.  Writes docs/stage_times.png and docs/stage_times.md.

    python3 tools/eval/stage_times.py [--duration 30] [--runs 1]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

# stage label, trace span name
STAGES = [
    ("baseline check + undistortion (gate)", "pipeline.gate:image"),
    ("SIFT extraction", "pipeline.matching.sift:key_image"),
    ("matching", "pipeline.matching.matcher:features"),
    ("five-point", "pipeline.five_point:matches"),
    ("triangulation", "pipeline.triangulator:relative_pose"),
    ("BPA densification", "pipeline.bpa:cloud"),
    ("map crop + ray insertion", "pipeline.map:cloud"),
    ("collision check", "pipeline.query:collision_check"),
]
THESIS_CPU = {"SIFT extraction": 0.46, "matching": 0.025, "cycle": 0.55}
THESIS_GPU = {"SIFT extraction": 0.08, "matching": 0.012, "cycle": 0.15}


def stage_durations(trace):
    ev = common.load_trace(trace)
    by = {}
    for e in ev:
        by.setdefault(e["name"], []).append(e)
    out = {}
    # the gate's callback that emitted a key image (baseline check + undistortion): the gate
    # holds a frame until a pose at or after its stamp arrives, so the emitting callback is a
    # gate:image or a gate:pose span; take the longest gate span that ended within 20 ms before (2 ms
    # after) each sift:key_image span started (all other gate callbacks only check the baseline)
    gates = sorted(by.get("pipeline.gate:image", []) + by.get("pipeline.gate:pose", []), key=lambda e: e["ts"] + e["dur"])
    ends = [g["ts"] + g["dur"] for g in gates]
    import bisect
    key_gate = []
    for s in by.get("pipeline.matching.sift:key_image", []):
        hi = bisect.bisect_right(ends, s["ts"] + 2000.0)  # 2 workers: sift may start first
        lo = bisect.bisect_left(ends, s["ts"] - 20000.0)
        if hi > lo:
            key_gate.append(max(g["dur"] for g in gates[lo:hi]) * 1e-6)
    for label, name in STAGES:
        if name == "pipeline.gate:image":
            out[label] = key_gate
        else:
            out[label] = [e["dur"] * 1e-6 for e in by.get(name, [])]
    out["_non_key_gate"] = [e["dur"] * 1e-6 for e in by.get("pipeline.gate:image", [])]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=30.0, help="wall seconds per run")
    ap.add_argument("--runs", type=int, default=1, help="runs per worker count")
    ap.add_argument("--graph", default="graphs/thesis.yaml")
    ap.add_argument("--reuse", action="store_true", help="analyse the traces of the last run again")
    a = ap.parse_args()
    cols = {}
    counts = {}
    bar = common.Progress(2 * a.runs, "stage times")
    for w in (1, 2):
        acc = {}
        for r in range(a.runs):
            tr = os.path.join(common.WORK, f"stage_w{w}_r{r}.json")
            if not (a.reuse and os.path.exists(tr)):
                common.run_dfg(a.graph, sets=[f"source.seed={r + 1}"], trace=tr,
                               clock="wall", workers=w, duration=a.duration,
                               log=os.path.join(common.WORK, f"stage_w{w}_r{r}.log"))
            for k, v in stage_durations(tr).items():
                acc.setdefault(k, []).extend(v)
            bar.step(f"{w} worker(s), run {r + 1}")
        cols[w] = acc
        counts[w] = len(acc["SIFT extraction"])

    lines = ["| stage | thesis CPU (mean) | thesis GPU (mean) | dfg 1 worker median / p90 | "
             "dfg 2 workers median / p90 |", "|---|---|---|---|---|"]
    cyc = {1: [0.0, 0.0], 2: [0.0, 0.0]}
    for label, _ in STAGES:
        cells = []
        for w in (1, 2):
            xs = cols[w][label]
            m, p = common.median(xs), common.pct(xs, 0.9)
            cyc[w][0] += m
            cyc[w][1] += p
            cells.append(f"{m * 1e3:.2f} / {p * 1e3:.2f} ms (n={len(xs)})")
        tc = THESIS_CPU.get(label)
        tg = THESIS_GPU.get(label)
        lines.append(f"| {label} | {f'{tc * 1e3:.0f} ms' if tc else '-'} | "
                     f"{f'{tg * 1e3:.0f} ms' if tg else '-'} | {cells[0]} | {cells[1]} |")
    lines.append(f"| **cycle (sum of stage medians / p90s)** | 550 ms | 150 ms | "
                 f"{cyc[1][0] * 1e3:.1f} / {cyc[1][1] * 1e3:.1f} ms | "
                 f"{cyc[2][0] * 1e3:.1f} / {cyc[2][1] * 1e3:.1f} ms |")
    ng = {w: common.median(cols[w]["_non_key_gate"]) for w in (1, 2)}
    lines.append("")
    lines.append(f"Gate callbacks on non-key frames (baseline check only): median "
                 f"{ng[1] * 1e6:.1f} us (1 worker), {ng[2] * 1e6:.1f} us (2 workers). "
                 f"Key images per run: {counts[1] // a.runs} / {counts[2] // a.runs}.")
    lf = os.path.join(common.WORK, "stage_load.txt")
    if not a.reuse or not os.path.exists(lf):
        with open(lf, "w") as fh:
            fh.write(f"{os.getloadavg()[0]:.1f}")
    lines.append(f"Load average (1 min) at the end of the runs: {open(lf).read()} on {os.cpu_count()} "
                 "cores (other users of the machine included).")
    table = "\n".join(lines)
    with open(os.path.join(common.TABLES, "stage_times.md"), "w") as f:
        f.write(table + "\n")
    print(table)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5))
    names = ["thesis CPU", "thesis GPU", "dfg 1 worker", "dfg 2 workers"]
    colors = plt.cm.tab10.colors
    bottoms = [0.0] * 4
    for i, (label, _) in enumerate(STAGES):
        vals = [THESIS_CPU.get(label, 0.0), THESIS_GPU.get(label, 0.0),
                common.median(cols[1][label]), common.median(cols[2][label])]
        vals = [0.0 if v != v else v for v in vals]
        ax.bar(names, vals, bottom=bottoms, color=colors[i % 10], label=label)
        bottoms = [b + v for b, v in zip(bottoms, vals)]
    # the thesis' remaining (unbroken-down) share of its cycle
    rest = [THESIS_CPU["cycle"] - bottoms[0], THESIS_GPU["cycle"] - bottoms[1], 0, 0]
    ax.bar(names, rest, bottom=bottoms, color="lightgray", label="thesis: other stages (not broken down here)")
    for k, v in enumerate([THESIS_CPU["cycle"], THESIS_GPU["cycle"], bottoms[2], bottoms[3]]):
        ax.text(k, v + 0.005, f"{v * 1e3:.0f} ms", ha="center")
    ax.set_ylabel("time per key-image cycle [s]")
    ax.set_title("Per-stage time of one key-image cycle (medians; thesis: means, fig. 6.6/6.7)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(common.OUT, "stage_times.png"), dpi=110)


if __name__ == "__main__":
    main()

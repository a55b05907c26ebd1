#!/usr/bin/env python3
"""Experiment 3 (thesis 6.4.2, table 6.3): response time to an emerging obstacle.

graphs/eval_response.yaml (table 6.2 parameters, deterministic clock, fixed per-node latencies):
the simulated drone flies up and down; at t0 = 8 s an obstacle appears 1.75 m ahead.
t1 = first forward collision check with HR >= HR_max (a controller state carrying the hit
rate) at or after t0; any such check before t0 is a false positive.  Five seeds per B_min.
Writes docs/response_time.md and docs/response_time.png.

    python3 tools/eval/response_time.py [--seeds 1 2 3 4 5] [--bmin 0.1 0.2 0.3]
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import names  # noqa: E402

T0 = 8.0          # appear_at of graphs/scenes/emerging_obstacle.yaml
HR_MAX = 0.1      # table 6.2
THESIS = {0.1: [1.1, 1.2, 1.0, 1.7, 1.4], 0.2: [1.6, 1.5, 1.7, 1.6, 1.9], 0.3: [1.9, 2.4, 1.8, 1.9, 2.6]}
THESIS_FP = {0.1: 1, 0.2: 0, 0.3: 0}


def forward_check(text):
    """True for a controller state that reports a forward (alpha 0) check's hit rate."""
    return (text.startswith("abort: forward") or "forward blocked" in text or "forward HR" in text
            or text.startswith("forward:"))


def analyse(csv):
    """(t1 or None, false positives = forward checks unsafe before t0, median hit distance at t1,
    t1 of the first unsafe forward check whose median hit distance is 1.2-2.0 m, i.e. consistent
    with the obstacle's face at 1.75 m)."""
    t1, fp, d1, t1_obst = None, 0, None, None
    for t, kind, nums, text in common.read_flight_csv(csv):
        if kind != "state" or not forward_check(text):
            continue
        if nums[0] >= HR_MAX - 1e-9:
            m = re.search(r"median distance ([0-9.]+) m", text)
            d = float(m.group(1)) if m else None
            if t < T0:
                fp += 1
            else:
                if t1 is None:
                    t1, d1 = t, d
                if t1_obst is None and d is not None and 1.2 <= d <= 2.0:
                    t1_obst = t
    return t1, fp, d1, t1_obst


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--bmin", type=float, nargs="+", default=[0.1, 0.2, 0.3])
    ap.add_argument("--graph", default=names.RESPONSE)
    ap.add_argument("--scene", default="", help=f"scene file instead of the graph's (e.g. {names.WIDE_RESPONSE_SCENE})")
    ap.add_argument("--tag", default="", help="suffix of the output files")
    ap.add_argument("--reuse", action="store_true", help="analyse the flight logs of the last run again")
    ap.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                    help="a parameter for every flight (dfg run --set), e.g. pipeline.depth.ambiguity_margin=0.1")
    common.add_jobs_argument(ap)
    a = ap.parse_args()
    with common.FlightPool(a.jobs) as pool:
        measure(a, pool)


def measure(a, pool):
    files = lambda b, s: (common.work(f"response{a.tag}_b{b}_s{s}.csv"),  # noqa: E731
                          common.work(f"response{a.tag}_b{b}_s{s}.log"))
    reused = lambda b, s: (a.reuse and os.path.exists(common.metrics_path(files(b, s)[1]))  # noqa: E731
                           and os.path.exists(files(b, s)[0]))
    for b in a.bmin:
        for s in a.seeds:
            if not reused(b, s):
                csv, lg = files(b, s)
                sets = [names.param(names.GATE, "min_baseline", b), names.param(names.SOURCE, "seed", s),
                        names.param(names.LOG, "file", csv)]
                if a.scene:
                    sets.append(names.param(names.SOURCE, "scene", a.scene))
                pool.submit((b, s), a.graph, sets=sets + a.set, log=lg)
    res = {}
    bar = common.Progress(len(a.seeds) * len(a.bmin), "response time")
    for b in a.bmin:
        for s in a.seeds:
            csv, lg = files(b, s)
            m = common.parse_metrics(common.metrics_path(lg)) if reused(b, s) else pool.result((b, s)).metrics
            t1, fp, d1, t1o = analyse(csv)
            res[(b, s)] = (None if t1 is None else t1 - T0, fp, m.node(names.GATE).published, d1,
                           None if t1o is None else t1o - T0)
            bar.step(f"B_min {b}, seed {s}")
    lines = ["| | " + " | ".join(f"thesis B_min={b} m | dfg B_min={b} m" for b in a.bmin) + " |",
             "|---|" + "---|---|" * len(a.bmin)]
    for i, s in enumerate(a.seeds):
        cells = []
        for b in a.bmin:
            th = THESIS.get(b, [])
            dt, fp, _, d1, dto = res[(b, s)]
            cells.append(f"{th[i]:.1f} s" if i < len(th) else "-")
            c = "not detected" if dt is None else f"{dt:.2f} s"
            if dt is not None and d1 is not None:
                c += f" @{d1:.2f} m"
            if dto is not None and dto != dt:
                c += f"; at 1.2-2 m: {dto:.2f} s"
            cells.append(c + (f" (FP {fp})" if fp else ""))
        lines.append(f"| run #{i + 1} (seed {s}) | " + " | ".join(cells) + " |")
    avg, med, fps, keys, det = [], [], [], [], []
    for b in a.bmin:
        dts = [res[(b, s)][0] for s in a.seeds if res[(b, s)][0] is not None]
        th = THESIS.get(b, [])
        avg.append((sum(th) / len(th) if th else float("nan"),
                    sum(dts) / len(dts) if dts else float("nan")))
        med.append(common.median(dts))
        fps.append((THESIS_FP.get(b, "-"), sum(res[(b, s)][1] for s in a.seeds),
                    sum(1 for s in a.seeds if res[(b, s)][1])))
        keys.append(common.median([res[(b, s)][2] for s in a.seeds]))
        det.append(len(dts))
    lines.append("| **average** | " + " | ".join(f"**{t:.2f} s** | **{d:.2f} s**" for t, d in avg) + " |")
    lines.append("| median | " + " | ".join(f"- | {m:.2f} s" for m in med) + " |")
    clean = []
    for b in a.bmin:
        d = [res[(b, s)][0] for s in a.seeds if res[(b, s)][0] is not None and res[(b, s)][1] == 0]
        clean.append(f"- | {sum(d) / len(d):.2f} s (n={len(d)})" if d else "- | - (n=0)")
    lines.append("| average over runs without false positives | " + " | ".join(clean) + " |")
    obst = []
    for b in a.bmin:
        d = [res[(b, s)][4] for s in a.seeds if res[(b, s)][4] is not None]
        obst.append(f"- | {common.median(d):.2f} s ({len(d)}/{len(a.seeds)} runs)" if d else "- | - (0 runs)")
    lines.append("| median t1 - t0 of the first check hitting at 1.2-2.0 m (the obstacle's face) | " + " | ".join(obst) + " |")
    lines.append("| detected | " + " | ".join(f"5/5 | {d}/{len(a.seeds)}" for d in det) + " |")
    lines.append("| false positives (unsafe checks before t0; runs affected) | " +
                 " | ".join(f"{t} | {n} ({r} runs)" for t, n, r in fps) + " |")
    lines.append("| key images per 20 s run (median) | " + " | ".join(f"- | {k:.0f}" for k in keys) + " |")
    table = "\n".join(lines)
    summary = {}
    for b in a.bmin:
        dts = [res[(b, s)][0] for s in a.seeds if res[(b, s)][0] is not None]
        face = [res[(b, s)][4] for s in a.seeds if res[(b, s)][4] is not None]
        summary[str(b)] = dict(n=len(a.seeds), detected=len(dts), median=common.median(dts),
                               average=sum(dts) / len(dts) if dts else float("nan"),
                               fp=sum(res[(b, s)][1] for s in a.seeds),
                               fp_runs=sum(1 for s in a.seeds if res[(b, s)][1]),
                               face_median=common.median(face), face_runs=len(face))
    common.write_result(f"response_time{a.tag}", table,
                        dict(graph=a.graph, scene=a.scene, seeds=a.seeds, bmin=summary))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, b in enumerate(a.bmin):
        th = THESIS.get(b, [])
        ax.scatter([k - 0.1] * len(th), th, color="gray", marker="s", label="thesis" if k == 0 else None)
        dts = [res[(b, s)][0] for s in a.seeds if res[(b, s)][0] is not None]
        ax.scatter([k + 0.1] * len(dts), dts, color="C0", label="dfg" if k == 0 else None)
    ax.axhline(1.0, color="C3", ls="--", lw=1, label="target at B_min 0.2 m: 1.0 s")
    ax.set_xticks(range(len(a.bmin)))
    ax.set_xticklabels([f"B_min {b} m" for b in a.bmin])
    ax.set_ylabel("response time t1 - t0 [s]")
    ax.set_title("Response to an emerging obstacle (table 6.3)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(common.out(f"response_time{a.tag}.png"), dpi=110)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Experiment 2: key images per second sustained with 1 and 2 worker threads.

Runs graphs/thesis.yaml on the wall clock with a tiny B_min (default 0.02 m), so that key
images are offered faster than the pipeline processes them; the queue policies of the graph
(sift input: 2 deep, drop_oldest) shed the excess.  Key images/s = sift outputs / run time;
drops per node from the executor's metrics.  Writes docs/throughput.md.

    python3 tools/eval/throughput.py [--duration 30] [--bmin 0.02]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=30.0, help="wall seconds per run")
    ap.add_argument("--bmin", type=float, default=0.02)
    ap.add_argument("--fps", type=float, default=30.0, help="camera rate (the thesis camera: 10 fps)")
    ap.add_argument("--graph", default="graphs/thesis.yaml")
    a = ap.parse_args()
    bar = common.Progress(2, "throughput")
    rows = []
    for w in (1, 2):
        log = os.path.join(common.WORK, f"throughput_w{w}.log")
        text, wall = common.run_dfg(a.graph, sets=[f"pipeline.gate.min_baseline={a.bmin}", f"source.fps={a.fps}"], clock="wall",
                                    workers=w, duration=a.duration, log=log)
        m, secs = common.parse_metrics(text)
        secs = secs or wall
        g, s, mp = m["pipeline.gate"], m["pipeline.matching.sift"], m["pipeline.map"]
        drops = ", ".join(f"{k} {v['drops']}" for k, v in m.items() if v["drops"])
        rows.append((w, secs, g["out"], s["inp"] - s["drops"], s["out"], m["pipeline.matching.matcher"]["out"], m["pipeline.bpa"]["inp"],
                     mp["out"], drops or "none", m["source"]["out"], m["source"]["counters"].get("timer_overrun", 0)))
        bar.step(f"{w} worker(s)")
    lines = [f"B_min = {a.bmin} m, camera {a.fps:.0f} fps, wall clock, {a.duration:.0f} s per run.", "",
             "| | thesis CPU | thesis GPU | dfg 1 worker | dfg 2 workers |", "|---|---|---|---|---|"]
    r1, r2 = rows
    lines.append(f"| key images offered by the gate / s | - | - | {r1[2] / r1[1]:.1f} | {r2[2] / r2[1]:.1f} |")
    lines.append(f"| key images processed by SIFT / s | ~2 | >6 | **{r1[3] / r1[1]:.1f}** | **{r2[3] / r2[1]:.1f}** |")
    lines.append(f"| SIFT outputs (features) / s | - | - | {r1[4] / r1[1]:.1f} | {r2[4] / r2[1]:.1f} |")
    lines.append(f"| map updates / s | - | - | {r1[7] / r1[1]:.1f} | {r2[7] / r2[1]:.1f} |")
    lines.append(f"| drops (node: count) | - | - | {r1[8]} | {r2[8]} |")
    lines.append(f"| simulator timer overruns (frames late) | - | - | {r1[10]} | {r2[10]} |")
    lines.append("")
    lines.append(f"Load average (1 min) at the end: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores.")
    table = "\n".join(lines)
    with open(os.path.join(common.TABLES, "throughput.md"), "w") as f:
        f.write(table + "\n")
    print(table)


if __name__ == "__main__":
    main()

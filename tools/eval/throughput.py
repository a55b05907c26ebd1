#!/usr/bin/env python3
"""Experiment 2: key images per second sustained with 1 and 2 worker threads.

Runs graphs/thesis.yaml on the wall clock with a tiny B_min (default 0.02 m), so that key
images are offered faster than the pipeline processes them; the queue policies of the graph
(sift input: 2 deep, drop_oldest) shed the excess.  Key images/s = sift outputs / run time;
drops per node from the executor's metrics (`dfg run --metrics`).  Writes
tools/eval/results/throughput.md (+ .json).

    python3 tools/eval/throughput.py [--duration 30] [--bmin 0.02]
"""
import argparse
import dataclasses
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import names  # noqa: E402


@dataclasses.dataclass
class Row:
    """One run's counts from its metrics."""
    workers: int
    seconds: float  # the run's wall time as dfg measured it
    offered: int  # key images the gate emitted
    processed: int  # key images SIFT took from its queue (received less dropped)
    features: int  # SIFT outputs
    matches: int  # matcher outputs
    clouds_in: int  # clouds into BPA
    maps: int  # map updates
    drops: str  # "node count, ..." or "none"
    frames: int  # simulator frames
    timer_overruns: int  # simulator frames late

    def rate(self, count):
        return count / self.seconds


def row(workers, metrics):
    m = metrics
    drops = ", ".join(f"{k} {v.drops}" for k, v in m.nodes.items() if v.drops)
    sift = m.node(names.SIFT)
    return Row(workers=workers, seconds=m.wall_seconds, offered=m.node(names.GATE).published,
               processed=sift.received - sift.drops, features=sift.published,
               matches=m.node(names.MATCHER).published, clouds_in=m.node(names.BPA).received,
               maps=m.node(names.MAP).published, drops=drops or "none",
               frames=m.node(names.SOURCE).published,
               timer_overruns=m.node(names.SOURCE).counters.get("timer_overrun", 0))


def table(a, r1, r2, load):
    lines = [f"B_min = {a.bmin} m, camera {a.fps:.0f} fps, wall clock, {a.duration:.0f} s per run.", "",
             "| | thesis CPU | thesis GPU | dfg 1 worker | dfg 2 workers |", "|---|---|---|---|---|"]
    lines.append(f"| key images offered by the gate / s | - | - | {r1.rate(r1.offered):.1f} | "
                 f"{r2.rate(r2.offered):.1f} |")
    lines.append(f"| key images processed by SIFT / s | ~2 | >6 | **{r1.rate(r1.processed):.1f}** | "
                 f"**{r2.rate(r2.processed):.1f}** |")
    lines.append(f"| SIFT outputs (features) / s | - | - | {r1.rate(r1.features):.1f} | {r2.rate(r2.features):.1f} |")
    lines.append(f"| map updates / s | - | - | {r1.rate(r1.maps):.1f} | {r2.rate(r2.maps):.1f} |")
    lines.append(f"| drops (node: count) | - | - | {r1.drops} | {r2.drops} |")
    lines.append(f"| simulator timer overruns (frames late) | - | - | {r1.timer_overruns} | {r2.timer_overruns} |")
    lines.append("")
    lines.append(f"Load average (1 min) at the end: {load:.1f} on {os.cpu_count()} cores.")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=30.0, help="wall seconds per run")
    ap.add_argument("--bmin", type=float, default=0.02)
    ap.add_argument("--fps", type=float, default=30.0, help="camera rate (the thesis camera: 10 fps)")
    ap.add_argument("--graph", default=names.THESIS)
    a = ap.parse_args()
    bar = common.Progress(2, "throughput")
    rows = []
    for w in (1, 2):
        run = common.run_dfg(a.graph, sets=[names.param(names.GATE, "min_baseline", a.bmin),
                                            names.param(names.SOURCE, "fps", a.fps)],
                             clock="wall", workers=w, duration=a.duration, log=common.work(f"throughput_w{w}.log"))
        rows.append(row(w, run.metrics))
        bar.step(f"{w} worker(s)")
    load = os.getloadavg()[0]
    common.write_result("throughput", table(a, *rows, load),
                        dict(graph=a.graph, bmin=a.bmin, fps=a.fps, duration=a.duration, load=load,
                             runs=[dataclasses.asdict(r) for r in rows]))


if __name__ == "__main__":
    main()

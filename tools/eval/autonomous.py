#!/usr/bin/env python3
"""Experiment 4 (thesis 6.5, figure 6.10): autonomous forward flight past two pylons.

graphs/thesis.yaml (pylons scene, 60 s of simulated time, deterministic clock) for six seeds.
The thesis gives no flight time; one decision of the autonomous controller takes about 4.2 s
(a 3.2 s baseline motion, then a 0.5 m step or a 1 s hold), and passing the pylons takes about
ten of them (0.5 m steps to 2.6 m, evasions sideways), so 40 s (the graph's own flight) cut
flights off that were still on their way.
Success = no collision and the true camera centre ends beyond the pylons (W z > 2.6 m: pylon
axes at z = 2.3 m, foot radius 0.3 m).  Writes docs/autonomous.md and docs/autonomous_paths.png
(top and side view; true path solid, IMU-estimated path dashed).

    python3 tools/eval/autonomous.py [--seeds 1 2 3 4 5 6]
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import names  # noqa: E402

PYLONS = [(-0.32, 2.3), (0.32, 2.3)]  # (W x, W z); S y left = -W x
PAST_Z = 2.6
_SUMMARY = re.compile(r"flight: ([0-9.]+) s, (\d+) collision\(s\)(.*?), smallest clearance ([-0-9.]+) m, "
                      r"path ([0-9.]+) m.*IMU position RMS error ([0-9.]+) m")


def flight_summary(text):
    """The flight_log node's summary line in a run's output (its collisions, first collision,
    smallest clearance, path length, IMU RMS error: not in the metrics); None when missing."""
    m = _SUMMARY.search(text)
    if not m:
        return None
    return dict(seconds=float(m.group(1)), collisions=int(m.group(2)), what=m.group(3),
                clearance=float(m.group(4)), path=float(m.group(5)), rms=float(m.group(6)))


def time_to_pass(rows, past_z=PAST_Z):
    """The first stamp (s) at which the true camera centre is beyond past_z in W z; None: never."""
    return next((r[0] for r in rows if r[1] == "truth" and len(r[2]) > 2 and r[2][2] > past_z), None)


def median_time(times):
    """Median of times to pass, a flight that never passed (None) counting as longer than any;
    None when that median is a flight that never passed."""
    t = sorted(float("inf") if x is None else x for x in times)
    if not t:
        return None
    m = t[len(t) // 2] if len(t) % 2 else 0.5 * (t[len(t) // 2 - 1] + t[len(t) // 2])
    return None if m == float("inf") else m


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5, 6])
    ap.add_argument("--graph", default=names.THESIS)
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds per flight")
    ap.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                    help="a parameter override for every flight (repeatable), e.g. a variant's one change")
    ap.add_argument("--tag", default="", help="suffix of the output files (a variant: common.VARIANTS)")
    common.add_jobs_argument(ap)
    a = ap.parse_args()
    with common.FlightPool(a.jobs) as pool:
        fly(a, pool)


def fly(a, pool):
    for s in a.seeds:
        pool.submit(s, a.graph, sets=[names.param(names.SOURCE, "seed", s),
                                      names.param(names.SOURCE, "duration", f"{a.duration:g}"),
                                      names.param(names.LOG, "file", common.work(f"autonomous{a.tag}_s{s}.csv"))]
                    + a.set, log=common.work(f"autonomous{a.tag}_s{s}.log"))
    bar = common.Progress(len(a.seeds), "autonomous flights")
    runs = []
    for s in a.seeds:
        csv = common.work(f"autonomous{a.tag}_s{s}.csv")
        run = pool.result(s)
        m = flight_summary(run.text)
        rows = common.read_flight_csv(csv)
        truth = [r[2][:3] for r in rows if r[1] == "truth"]
        passed_at = time_to_pass(rows)
        est = [r[2][:3] for r in rows if r[1] == "estimate"]
        coll = m["collisions"] if m else -1
        zmax_end = truth[-1][2] if truth else float("nan")
        ok = coll == 0 and zmax_end > PAST_Z
        nan = float("nan")
        runs.append(dict(seed=s, truth=truth, est=est, coll=coll, what=(m["what"] if m else ""),
                         clear=m["clearance"] if m else nan, path=m["path"] if m else nan,
                         rms=m["rms"] if m else nan, final=truth[-1] if truth else None, ok=ok,
                         passed_at=passed_at))
        bar.step(f"seed {s}: {'success' if ok else 'fail'}")
    lines = ["| seed | success | collisions | smallest clearance | time to pass | final position W (x, y, z) | path | IMU RMS error |",
             "|---|---|---|---|---|---|---|---|"]
    for r in runs:
        f = r["final"]
        tp = f"{r['passed_at']:.1f} s" if r["passed_at"] is not None else "never"
        lines.append(f"| {r['seed']} | {'yes' if r['ok'] else 'no'} | {r['coll']}{r['what']} | {r['clear']:.2f} m | "
                     f"{tp} | ({f[0]:.2f}, {f[1]:.2f}, {f[2]:.2f}) m | {r['path']:.1f} m | {r['rms']:.2f} m |")
    n = sum(r["ok"] for r in runs)
    median_pass = median_time([r["passed_at"] for r in runs])
    lines.append("")
    lines.append(f"Success: **{n}/{len(runs)}** (thesis 6.5: the pylons were passed in its flights); "
                 f"median time to pass {'never' if median_pass is None else f'{median_pass:.1f} s'} "
                 f"(beyond z = {PAST_Z} m; a flight that never passed counts as the longest), smallest clearance "
                 f"{min(r['clear'] for r in runs):.2f} m (from the body's surface).")
    table = "\n".join(lines)
    common.write_result(f"autonomous{a.tag}", table,
                        dict(graph=a.graph, sets=a.set, seeds=a.seeds, duration=a.duration, success=n,
                             n=len(runs), collided=sum(r["coll"] > 0 for r in runs),
                             median_pass_s=median_pass,
                             min_clearance=min(r["clear"] for r in runs),
                             rms=common.median([r["rms"] for r in runs])))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (top, side) = plt.subplots(1, 2, figsize=(11, 5))
    for k, r in enumerate(runs):
        c = f"C{k % 10}"
        tx = [p[0] for p in r["truth"]]
        tz = [p[2] for p in r["truth"]]
        ty = [-p[1] for p in r["truth"]]
        ex = [p[0] for p in r["est"]]
        ez = [p[2] for p in r["est"]]
        ey = [-p[1] for p in r["est"]]
        top.plot(tx, tz, color=c, lw=1.2, label=f"seed {r['seed']} ({'ok' if r['ok'] else 'fail'})")
        top.plot(ex, ez, color=c, lw=0.8, ls="--")
        side.plot(tz, ty, color=c, lw=1.2)
        side.plot(ez, ey, color=c, lw=0.8, ls="--")
    for (px, pz) in PYLONS:
        top.add_patch(plt.Circle((px, pz), 0.3, color="k", alpha=0.3))
        side.add_patch(plt.Rectangle((pz - 0.3, -1.0), 0.6, 1.8, color="k", alpha=0.2))
    top.set_xlabel("W x (right) [m]")
    top.set_ylabel("W z (forward) [m]")
    top.set_title("top view (solid: true, dashed: IMU estimate)")
    top.set_aspect("equal")
    top.legend(fontsize=7)
    side.set_xlabel("W z (forward) [m]")
    side.set_ylabel("-W y (up, from the start) [m]")
    side.set_title("side view (pylons grey; floor at -1 m)")
    fig.suptitle("Autonomous flights past two pylons (cf. thesis figure 6.10)")
    fig.tight_layout()
    fig.savefig(common.out(f"autonomous_paths{a.tag}.png"), dpi=110)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Experiment 5 (thesis 6.6, table 6.4): assisted flights towards four obstacles.

graphs/eval_assisted.yaml (table 6.2 pipeline, controller in assisted mode, HR_max 0.15, d_crit
2 m, B_min 0.2 m, automatic baseline motion) on the four graphs/scenes/assisted_*.yaml scenes
(operator: 0.5 m/s towards the obstacle from 5 m), N seeds each.  Stop = the controller's first
hold_obstacle state; its clearance (true distance from the drone's body surface to the obstacle,
drone_source truth_state) decides: success = stopped without contact and not while the obstacle
was farther than d_crit (strict) or d_crit + 0.5 m (tolerant, for reconstruction error);
stopping farther away = false positive; no stop = miss.  Writes tools/eval/results/assisted.md.

    python3 tools/eval/assisted.py [--seeds 1 2 ... 10] [--graph G --tag _T]   # a variant
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import names  # noqa: E402

# label, scene file, the thesis' success rate (%)
SCENES = [("textured pylon", names.TEXTURED_PYLON, 100),
          ("weakly textured pylon", names.WEAK_PYLON, 50),
          ("person", names.PERSON, 80),
          ("wiry frame", names.WIRY_FRAME, 30)]
TARGET = {"textured pylon": 95, "weakly textured pylon": 80, "person": 95, "wiry frame": 70}
D_CRIT = 2.0
TOL = 0.5
# The stop the collision-check work aims at: between 1.2 m (room to brake and to turn away) and
# d_crit; the strict rule above counts any stop nearer than d_crit without contact.
BAND = (1.2, 2.0)


def analyse(csv):
    stop_t, clearance, collided, qd = None, None, False, None
    last_clear = None
    for t, kind, nums, text in common.read_flight_csv(csv):
        if kind == "clearance":
            last_clear = nums[0]
            if nums[1] == 1.0:
                collided = True
        elif kind == "state" and text.startswith("hold_obstacle") and stop_t is None:
            stop_t, clearance = t, last_clear
            m = re.search(r"median distance ([0-9.]+) m", text)
            qd = float(m.group(1)) if m else None
            if collided:
                break
    return stop_t, clearance, collided, qd


def tally(flights):
    """One obstacle's flights, each analyse()'s (stop time, clearance, contact, hit distance):
    the counts of each rule and the clearances at the stops."""
    strict = tol = fp = miss = band = 0
    cl, qds = [], []
    for t, c, coll, q in flights:
        if q is not None and not coll and t is not None:
            qds.append(q)
        if t is None or coll:
            miss += 1
            continue
        cl.append(c)
        strict += c <= D_CRIT
        band += BAND[0] <= c <= BAND[1]
        if c <= D_CRIT + TOL:
            tol += 1
        else:
            fp += 1
    return dict(n=len(flights), strict=strict, tolerant=tol, fp=fp, miss=miss, band=band,
                clearance=common.median(cl), hit_distance=common.median(qds),
                clearance_min=min(cl) if cl else None, clearance_max=max(cl) if cl else None)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(1, 11)))
    ap.add_argument("--graph", default=names.ASSISTED)
    ap.add_argument("--tag", default="", help="suffix of the output files (a variant: common.VARIANTS)")
    ap.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                    help="a parameter for every flight (dfg run --set), e.g. controller.check=corridor")
    ap.add_argument("--reuse", action="store_true", help="analyse the flight logs of the last run again")
    ap.add_argument("--scenes", nargs="+", default=None, metavar="LABEL=FILE",
                    help="fly these scenes instead of the thesis' four (scene files as the source's "
                         "scene parameter takes them, e.g. 'lamp post=scenes/assisted_lamp_post.yaml')")
    common.add_jobs_argument(ap)
    a = ap.parse_args()
    a.scene_list = SCENES if a.scenes is None else [parse_scene(s) for s in a.scenes]
    with common.FlightPool(a.jobs) as pool:
        run(a, pool)


def parse_scene(arg):
    """'label=file' -> (label, file, None): a scene of one's own has no thesis figure."""
    label, sep, scene = arg.partition("=")
    if not sep or not label or not scene.endswith(".yaml"):
        raise SystemExit(f"--scenes: expected LABEL=FILE.yaml, got '{arg}'")
    return label, scene, None


def run(a, pool):
    stem = lambda scene, s: f"assisted{a.tag}_{os.path.basename(scene)[:-5]}_s{s}"  # noqa: E731
    for _, scene, _ in a.scene_list:
        for s in a.seeds:
            csv = common.work(f"{stem(scene, s)}.csv")
            if not (a.reuse and os.path.exists(csv)):
                pool.submit((scene, s), a.graph, sets=[names.param(names.SOURCE, "scene", scene),
                                                       names.param(names.SOURCE, "seed", s),
                                                       names.param(names.LOG, "file", csv)] + a.set,
                            log=common.work(f"{stem(scene, s)}.log"))
    bar = common.Progress(len(a.scene_list) * len(a.seeds), f"assisted flights {a.graph}")
    summary = {}
    lines = ["| obstacle | thesis success | target | dfg success (strict: stop at <= 2.0 m) | "
             "dfg success (tolerant: <= 2.5 m) | false positives (stop farther) | misses / contacts | "
             "median clearance at the stop (true) / query's median hit distance | "
             "stops in 1.2-2.0 m (nearest-farthest) |", "|---|---|---|---|---|---|---|---|---|"]
    for label, scene, thesis in a.scene_list:
        flights = []
        for s in a.seeds:
            csv = common.work(f"{stem(scene, s)}.csv")
            if not (a.reuse and os.path.exists(csv)):
                pool.result((scene, s))
            flights.append(analyse(csv))
            bar.step(f"{label}, seed {s}")
        r = tally(flights)
        summary[label] = r
        n, strict, tol, band = r["n"], r["strict"], r["tolerant"], r["band"]
        thesis_cell = "-" if thesis is None else f"{thesis}%"
        target_cell = f"{TARGET[label]}%" if label in TARGET else "-"
        spread = (f" ({r['clearance_min']:.2f}-{r['clearance_max']:.2f} m)"
                  if r["clearance_min"] is not None else "")
        lines.append(f"| {label} | {thesis_cell} | {target_cell} | {100 * strict / n:.0f}% ({strict}/{n}) | "
                     f"{100 * tol / n:.0f}% ({tol}/{n}) | {r['fp']} | {r['miss']} | "
                     f"{r['clearance']:.2f} m / {r['hit_distance']:.2f} m | "
                     f"{100 * band / n:.0f}% ({band}/{n}){spread} |")
    table = "\n".join(lines)
    common.write_result(f"assisted{a.tag}", table,
                        dict(graph=a.graph, sets=a.set, seeds=a.seeds, obstacles=summary))


if __name__ == "__main__":
    main()

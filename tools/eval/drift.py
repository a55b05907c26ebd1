#!/usr/bin/env python3
"""Drift of the pose estimate (thesis table 6.1's form): IMU only, IMU + altitude, + vision.

`graphs/eval_drift.yaml` flies a scene's own operator script for 60 s, with three estimates
side by side on the same navdata: `imu` (the thesis: IMU only), `imu_altitude` (the simulated
ultrasonic altimeter's height fused, nodes/pose_integrator) and `vision` (that pose corrected by
the camera's tracked landmarks, nodes/visual_correction). Per
seed, each estimate's whole trajectory is compared with the truth at the same stamps: RMS
position (3-D, and split into vertical and horizontal), RMS rotation. Two scenes: the sway track
(a floor only below the drone) and the boxes track (the same motion over crates and tables of
0.3-0.75 m, where the altimeter's reading jumps by their height).

    python3 tools/eval/drift.py                  # 10 seeds on each scene
    python3 tools/eval/drift.py --seeds 1 2 --jobs 2
    python3 tools/eval/drift.py --set vision.map_size=1500 --tag _kept   # a variant

Writes tools/eval/results/drift<tag>.md (+ .json).
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402  (also: the path to Debian's numpy under another python3)
import localization  # noqa: E402  (trajectory(): table 6.1's RMS against the truth)
import mcap_lite  # noqa: E402
import numpy as np  # noqa: E402

GRAPH = "graphs/eval_drift.yaml"
SCENES = [("sway track", "scenes/sway_track.yaml"), ("boxes track", "scenes/boxes_track.yaml")]
ESTIMATES = [("IMU (thesis)", "imu/pose"), ("IMU + altitude", "imu_altitude/pose"),
             ("IMU + altitude + vision", "vision/pose")]
TRUTH = "source/ground_truth"
TARGET_M = 0.2  # RMS position over a 60 s flight
TARGET_DEG = 0.3  # RMS rotation over a 60 s flight


def split_rms(est, truth):
    """RMS of the vertical and the horizontal position error. W is the camera at start-up and
    every scene starts level, so W's up is -y: vertical is y, horizontal x and z."""
    ts = sorted(truth)
    pairs = [(e, g) for s, e in est.items() if (g := localization.nearest(ts, truth, s, 1e-6)) is not None]
    d = np.array([e["t"] for e, _ in pairs], dtype=float) - np.array([g["t"] for _, g in pairs], dtype=float)
    return (math.sqrt(float(np.mean(d[:, 1] ** 2))),
            math.sqrt(float(np.mean(d[:, 0] ** 2 + d[:, 2] ** 2))))


def analyse(path):
    streams = {TRUTH: {}}
    streams.update({topic: {} for _, topic in ESTIMATES})
    for topic, _, m in mcap_lite.messages(path, topics=set(streams)):
        streams[topic][round(m["stamp"], 6)] = m
    out = {}
    for name, topic in ESTIMATES:
        if not streams[topic]:
            raise SystemExit(f"drift: {path} holds no message on {topic} (recorded with --edges "
                             f"{','.join(streams)}?)")
        r = localization.trajectory(streams[topic], streams[TRUTH], 1e-6)
        r["rms_vertical"], r["rms_horizontal"] = split_rms(streams[topic], streams[TRUTH])
        out[name] = r
    return out


def fmt(xs, digits=2):
    xs = sorted(xs)
    return f"{common.median(xs):.{digits}f} ({xs[0]:.{digits}f}-{xs[-1]:.{digits}f})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(1, 11)))
    ap.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                    help="a parameter override for every flight (repeatable)")
    ap.add_argument("--tag", default="", help="suffix of the result files (a variant)")
    common.add_jobs_argument(ap)
    a = ap.parse_args()
    edges = ",".join([TRUTH] + [t for _, t in ESTIMATES])
    bar = common.Progress(len(SCENES) * len(a.seeds), "drift")
    results = {}
    with common.FlightPool(a.jobs) as pool:
        for label, scene in SCENES:
            for s in a.seeds:
                rec = common.work(f"drift{a.tag}_{os.path.basename(scene)}_{s}.mcap")
                if os.path.exists(rec):
                    os.remove(rec)
                pool.submit((scene, s), GRAPH,
                            sets=[f"source.seed={s}", f"source.scene={scene}"] + a.set,
                            log=rec + ".log", extra=["--record", rec, "--edges", edges])
        for label, scene in SCENES:
            per_seed = []
            for s in a.seeds:
                run = pool.result((scene, s))
                rec = common.work(f"drift{a.tag}_{os.path.basename(scene)}_{s}.mcap")
                r = analyse(rec)
                c = run.metrics.nodes["imu_altitude"].counters
                r["new_surfaces"] = c.get("height_new_surface", 0)
                r["fused"] = c.get("height_fused", 0)
                v = run.metrics.nodes["vision"].counters
                r["vision_fused"], r["vision_rejected"] = v.get("fused", 0), v.get("rejected", 0)
                per_seed.append(r)
                bar.step(f"{label}, seed {s}")
            results[label] = per_seed
    lines = [f"`{GRAPH}`" + "".join(f" `--set {x}`" for x in a.set)
             + ": 60 s flights of each scene's operator script (camera at 10 fps), seeds "
             f"{', '.join(map(str, a.seeds))}; the three estimates from the same navdata of each flight. "
             "Median (smallest-largest) over seeds.", ""]
    lines += ["| scene | estimate | RMS position | vertical | horizontal | RMS rotation | altimeter readings fused | new surfaces |",
              "|---|---|---|---|---|---|---|---|"]
    for label, per_seed in results.items():
        for name, _ in ESTIMATES:
            rows = [r[name] for r in per_seed]
            fused = (fmt([r["fused"] for r in per_seed], 0), fmt([r["new_surfaces"] for r in per_seed], 0)) \
                if name != ESTIMATES[0][0] else ("-", "-")
            lines.append(f"| {label} | {name} | {fmt([x['rms_trans'] for x in rows])} m | "
                         f"{fmt([x['rms_vertical'] for x in rows])} m | {fmt([x['rms_horizontal'] for x in rows])} m | "
                         f"{fmt([x['rms_rot'] for x in rows])} deg | {fused[0]} | {fused[1]} |")
    vis = ESTIMATES[-1][0]
    lines += ["", "Visual measurements (PnP poses) per flight: "
              + "; ".join(f"{label} {fmt([r['vision_fused'] for r in per_seed], 0)} fused, "
                          f"{fmt([r['vision_rejected'] for r in per_seed], 0)} gated"
                          for label, per_seed in results.items()) + " (of 600 frames)."]
    worst = max(common.median([r[vis]["rms_trans"] for r in per_seed]) for per_seed in results.values())
    worst_rot = max(common.median([r[vis]["rms_rot"] for r in per_seed]) for per_seed in results.values())
    lines += ["", f"Targets (IMU + altitude + vision): RMS position at most {TARGET_M} m over 60 s: "
              + ("reached" if worst <= TARGET_M else f"not reached ({worst:.2f} m median on the worse scene)")
              + f"; RMS rotation at most {TARGET_DEG} deg: "
              + ("reached" if worst_rot <= TARGET_DEG else f"not reached ({worst_rot:.2f} deg median on the worse scene)")
              + "."]
    common.write_result("drift" + a.tag, "\n".join(lines), results)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Experiment 6 (thesis 6.2, 6.3; table 6.1, figure 6.5): localization and relative motion.

For each B_min the graph runs once per seed with a recording of the five-point step's relative
poses (the IMU prior of both key images and, where refined, the five-point estimate), the ground
truth and the IMU-integrated pose stream (`dfg run --record`, zstd-compressed, decoded by
mcap_lite.py). Per key-image pair, camera 2's motion in camera 1 (R_1^T R_2, R_1^T (c_2 - c_1))
is compared with the truth: rotation error (deg), translation error (m, and % of the true
baseline), baseline-direction error (deg). The five-point estimate keeps the IMU baseline length
(thesis 4.2.2), so its translation differs from the IMU's only in direction. The whole flight's
IMU-integrated trajectory against the truth gives table 6.1's RMS translation and rotation.

    python3 tools/eval/localization.py                     # simulator: graphs/eval_localization.yaml
    python3 tools/eval/localization.py --euroc             # also the EuRoC excerpt (../shared/data):
                                                           # its IMU trajectory over 145 s

Writes tools/eval/results/localization.md (+ .json) and docs/localization.png.
"""
import argparse
import bisect
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402  (also: the path to Debian's numpy under another python3)
import mcap_lite  # noqa: E402
import names  # noqa: E402
import numpy as np  # noqa: E402

BMINS = [0.1, 0.2, 0.3, 0.5, 0.7, 1.0]
OUTPUTS = (names.RELATIVE_POSE, names.GROUND_TRUTH, names.INTEGRATED_POSE)


def outputs(flat):
    """The recorded outputs: as the pipeline's include names them, or as a flat graph does."""
    return tuple(names.flat(o) for o in OUTPUTS) if flat else OUTPUTS


def mat(R):
    """A pose message's row-major rotation as a 3x3 matrix."""
    return np.asarray(R, dtype=float).reshape(3, 3)


def angle(R):
    """The rotation angle of R (deg)."""
    return math.degrees(math.acos(float(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0))))


def relative(p1, p2):
    """Camera 2's rotation and centre in camera 1's frame."""
    R1 = mat(p1["R"])
    return R1.T @ mat(p2["R"]), R1.T @ (np.asarray(p2["t"], dtype=float) - np.asarray(p1["t"], dtype=float))


def errors(est, truth):
    (Re, te), (Rt, tt) = est, truth
    rot = angle(Rt.T @ Re)
    dt = float(np.linalg.norm(te - tt))
    b = float(np.linalg.norm(tt))
    cosd = float(te @ tt) / max(1e-12, float(np.linalg.norm(te)) * b)
    return dict(rot=rot, trans=dt, trans_pct=100 * dt / max(1e-9, b),
                dir=math.degrees(math.acos(max(-1.0, min(1.0, cosd)))), baseline=b)


def nearest(stamps, table, s, tol):
    i = bisect.bisect_left(stamps, s)
    best = None
    for j in (i - 1, i):
        if 0 <= j < len(stamps) and abs(stamps[j] - s) <= tol and (
                best is None or abs(stamps[j] - s) < abs(best - s)):
            best = stamps[j]
    return table[best] if best is not None else None


def trajectory(est, truth, tol):
    """RMS position (m) and rotation (deg) error of the IMU-integrated poses `est` against the
    truth at the same stamps (table 6.1); both dicts stamp -> pose message."""
    ts = sorted(truth)
    pairs = [(e, g) for s, e in est.items() if (g := nearest(ts, truth, s, tol)) is not None]
    if not pairs:
        return dict(rms_trans=float("nan"), rms_rot=float("nan"), samples=0)
    d = np.array([e["t"] for e, _ in pairs], dtype=float) - np.array([g["t"] for _, g in pairs], dtype=float)
    rot = np.array([angle(mat(g["R"]).T @ mat(e["R"])) for e, g in pairs])
    return dict(rms_trans=math.sqrt(float(np.sum(d * d)) / len(pairs)),
                rms_rot=math.sqrt(float(np.sum(rot * rot)) / len(pairs)), samples=len(pairs))


def analyse(path, tol, flat=False):
    relative_pose, ground_truth, integrated_pose = outputs(flat)
    truth, est, pairs = {}, {}, []
    for topic, _, m in mcap_lite.messages(path):
        if topic == ground_truth:
            truth[round(m["stamp"], 6)] = m
        elif topic == integrated_pose:
            est[round(m["stamp"], 6)] = m
        elif topic == relative_pose:
            pairs.append(m)
    ts = sorted(truth)
    out = []
    for p in pairs:
        a = nearest(ts, truth, round(p["first"]["stamp"], 6), tol)
        b = nearest(ts, truth, round(p["second"]["stamp"], 6), tol)
        if a is None or b is None:
            continue
        t_rel = relative(a, b)
        row = dict(stamp=p["second"]["stamp"], refined=p["refined"],
                   imu=errors(relative(p["first"], p["second_prior"]), t_rel))
        if p["refined"]:
            row["five_point"] = errors(relative(p["first"], p["second"]), t_rel)
        out.append(row)
    return out, trajectory(est, truth, tol)


def summary(rows, key, field):
    xs = [r[key][field] for r in rows if key in r]
    return dict(median=common.median(xs), p25=common.pct(xs, 0.25), p75=common.pct(xs, 0.75), n=len(xs))


def experiment(name, graph, seeds, bmins, sets, tol, bar, flat=False):
    res = {}
    for b in bmins:
        rows, trajs = [], []
        for s in seeds:
            rec = common.work(f"loc_{name}_{b}_{s}.mcap")
            if os.path.exists(rec):
                os.remove(rec)
            gate = names.flat(names.GATE) if flat else names.GATE
            cmd_sets = [names.param(gate, "min_baseline", b)] + [x.format(seed=s) for x in sets]
            common.run_dfg(graph, sets=cmd_sets, log=rec + ".log",
                           extra=["--record", rec, "--edges", ",".join(outputs(flat))])
            r, t = analyse(rec, tol, flat)
            rows += r
            trajs.append(t)
            os.remove(rec)
            bar.step(f"{name} B_min {b}, seed {s}: {len(r)} pairs")
        res[str(b)] = dict(
            pairs=len(rows), refined=sum(1 for r in rows if r["refined"]),
            baseline=summary(rows, "imu", "baseline"),
            imu={f: summary(rows, "imu", f) for f in ("rot", "trans", "trans_pct", "dir")},
            five_point={f: summary(rows, "five_point", f) for f in ("rot", "dir")},
            rms_trans=common.median([t["rms_trans"] for t in trajs]),
            rms_rot=common.median([t["rms_rot"] for t in trajs]))
    return res


def table(name, res, note):
    f = lambda d, k=2: "-" if d["n"] == 0 else f"{d['median']:.{k}f} ({d['p25']:.{k}f}-{d['p75']:.{k}f})"  # noqa: E731
    lines = [f"**{name}**: {note}", "",
             "| B_min | key-image pairs (refined) | true baseline | IMU rotation error | IMU translation error | "
             "IMU direction error | five-point rotation error | five-point direction error |",
             "|---|---|---|---|---|---|---|---|"]
    for b, r in res.items():
        lines.append(f"| {b} m | {r['pairs']} ({r['refined']}) | {f(r['baseline'])} m | {f(r['imu']['rot'])} deg | "
                     f"{f(r['imu']['trans'], 3)} m = {f(r['imu']['trans_pct'], 1)}% | {f(r['imu']['dir'], 1)} deg | "
                     f"{f(r['five_point']['rot'])} deg | {f(r['five_point']['dir'], 1)} deg |")
    lines += ["", "Medians (25th-75th percentile) over every key-image pair of every seed."]
    return lines


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for name, res, style in results:
        bs = [float(b) for b in res]
        for key, label, mk in (("imu", "IMU", "o"), ("five_point", "five-point", "s")):
            for k, field in enumerate(("rot", "dir")):
                d = [res[b][key][field] for b in res]
                ok = [i for i, x in enumerate(d) if x["n"]]
                ax[k].errorbar([bs[i] for i in ok], [d[i]["median"] for i in ok],
                               yerr=[[d[i]["median"] - d[i]["p25"] for i in ok],
                                     [d[i]["p75"] - d[i]["median"] for i in ok]],
                               fmt=style + mk, capsize=3, label=f"{label} ({name})")
    ax[0].set_ylabel("rotation error of the relative motion [deg]")
    ax[1].set_ylabel("baseline direction error [deg]")
    for a in ax:
        a.set_xlabel("B_min [m]")
        a.set_yscale("log")
        a.grid(alpha=0.3)
    ax[1].legend(fontsize=8)
    fig.suptitle("relative motion between key images against ground truth (median, 25-75%)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--bmin", type=float, nargs="+", default=BMINS)
    ap.add_argument("--graph", default=names.LOCALIZATION)
    ap.add_argument("--euroc", action="store_true", help=f"also {names.EUROC} on DFG_DATA")
    a = ap.parse_args()
    data = os.environ.get("DFG_DATA", os.path.join(common.REPO, "..", "shared", "data"))
    euroc_dir = os.path.join(data, "euroc_v1_01_easy_micro")
    euroc = a.euroc and os.path.isdir(euroc_dir)
    if a.euroc and not euroc:
        print(f"EuRoC skipped: {euroc_dir} not found (set DFG_DATA)", file=sys.stderr)
    bar = common.Progress(len(a.bmin) * len(a.seeds) + (1 if euroc else 0), "relative motion")
    sim = experiment("simulator", a.graph, a.seeds, a.bmin, [names.param(names.SOURCE, "seed", "{seed}")], 1e-6, bar)
    out = dict(simulator=sim)
    lines = table("Simulator", sim, f"`{a.graph}` (sway track, 40 s, seeds {', '.join(map(str, a.seeds))})")
    lines += ["", "IMU-integrated trajectory against the truth over the whole flight (table 6.1 form; median over "
              "seeds; the same for every B_min, the gate does not feed back): RMS position "
              f"{sim[str(a.bmin[0])]['rms_trans']:.2f} m, RMS rotation {sim[str(a.bmin[0])]['rms_rot']:.2f} deg."]
    plots = [("simulator", sim, "-")]
    if euroc:
        # The excerpt's 95 images (4.7 s) hold no sideways or vertical motion of 0.1 m (one key
        # image at B_min 0.1 m): its relative motion is measured on the lcd_frames pairs by the
        # five_point tests (nodes/five_point/README.md). Here: the IMU-integrated trajectory over
        # the whole 145.6 s flight (replay_span: all).
        eu = experiment("EuRoC", names.EUROC, [0], [0.1],
                        [names.param(names.SOURCE, "dataset", euroc_dir),
                         names.param(names.SOURCE, "replay_span", "all")],
                        0.006, bar, flat=True)
        out["euroc"] = eu
        r = eu["0.1"]
        lines += ["", f"**EuRoC V1_01_easy excerpt** (`{names.EUROC}`, `replay_span: all`): the "
                  f"IMU-integrated trajectory over the whole 145.6 s flight against the motion-capture truth: "
                  f"RMS position {r['rms_trans']:.2f} m, RMS rotation {r['rms_rot']:.2f} deg. The navdata "
                  "there is derived from the ground truth plus the configured noise (nodes/drone_source/README.md), "
                  "so this measures the integrator and the noise model, not a real velocity sensor. "
                  f"Key-image pairs in the 4.7 s of images at B_min 0.1 m: {r['pairs']}."]
    plot(plots, common.out("localization.png"))
    common.write_result("localization", "\n".join(lines), out)


if __name__ == "__main__":
    main()

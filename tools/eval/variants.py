#!/usr/bin/env python3
"""The improvements beyond the thesis, side by side with its configuration.

A variant is a set of graph files: graphs/thesis<suffix>.yaml (autonomous flight),
graphs/eval_response<suffix>.yaml (response time) and graphs/eval_assisted<suffix>.yaml (assisted
flights); the thesis' own configuration has the empty suffix. The depth-filter variants fly
their own autonomous graphs (graphs/dense.yaml, and the main graph for dense_vision) and every
frame (B_min 0.1 mm) in the response experiment.  This command runs experiments 3,
4 and 5 for the variants asked for (their tools write results/<experiment><suffix>.json) and then
writes one comparison table per experiment, a column per variant, the thesis' figures first:
results/variants_assisted.md, variants_response.md, variants_autonomous.md.

    python3 tools/eval/variants.py                 # every variant, every experiment (~15 min each)
    python3 tools/eval/variants.py --only imu --experiments assisted
    python3 tools/eval/variants.py --tables        # only rebuild the tables from the results
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import names  # noqa: E402

# (name, file suffix, what differs from the thesis configuration[, per experiment: (graph, more
# arguments) where the suffix rule does not give them])
DENSE_RESPONSE = ["--bmin", "0.0001"]
MAIN_AT_10_FPS = ["--set", "source.fps=10", "--set", "pipeline.depth.reference_max_frames=10",
                  "--set", "pipeline.depth.fill_frames=2"]
VARIANTS = [
    ("thesis", "", "table 6.2 as in the thesis: five-point refinement of the IMU prior"),
    ("imu", "_imu", "the IMU relative pose between key images, no five-point refinement "
                    "(five_point refinement: none)"),
    ("anchored", "_anchored", "the five-point refinement started from the IMU relative pose and held "
                              "to it as a soft constraint (five_point refinement: imu_anchored)"),
    ("flow", "_flow", "the imu variant with optical-flow tracks between key images (flow_matcher: "
                      "Shi-Tomasi corners, pyramidal Lucas-Kanade, forward-backward check) instead "
                      "of SIFT and ratio matching"),
    ("dense", "_dense", "the depth filter (nodes/depth_filter, every frame with its IMU pose) in place of "
                        "the two-view chain; the altimeter fused in the autonomous flight",
     {"autonomous": (names.MAIN_DENSE, []), "response": (None, DENSE_RESPONSE)}),
    ("dense_vision", "_dense_vision", "the main graph's pipeline: dense with the IMU pose corrected by the "
                                      "camera (nodes/visual_correction) in front of the depth filter; in "
                                      "experiment 4 with the thesis' controller (the main graph's is look_first) "
                                      "and, as every column here, the thesis' 10 fps camera (the main graph's "
                                      "is 20 fps; its frame-counted depth-filter parameters back at their "
                                      "10 fps values)",
     {"autonomous": (names.MAIN, ["--set", "controller.mode=autonomous", "--set", "controller.check=rectangle"]
                     + MAIN_AT_10_FPS),
      "response": (None, DENSE_RESPONSE)}),
]

# experiment: (tool, the thesis configuration's graph, more arguments, tag of the result files)
EXPERIMENTS = {
    "response": ("response_time.py", names.RESPONSE, ["--scene", names.WIDE_RESPONSE_SCENE], "_wide"),
    "autonomous": ("autonomous.py", names.THESIS, [], ""),
    "assisted": ("assisted.py", names.ASSISTED, [], ""),
}


def result(exp, suffix):
    tag = suffix + EXPERIMENTS[exp][3]
    p = os.path.join(common.TABLES, f"{ {'response': 'response_time'}.get(exp, exp)}{tag}.json")
    return json.load(open(p)) if os.path.exists(p) else None


def run(exp, suffix, jobs=1, own=None):
    tool, graph, extra, tag = EXPERIMENTS[exp]
    own_graph, own_extra = (own or {}).get(exp, (None, []))
    cmd = [sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), tool),
           "--graph", own_graph or names.variant(graph, suffix), "--tag", suffix + tag,
           "--jobs", str(jobs)] + extra + own_extra
    subprocess.run(cmd, cwd=common.REPO, check=True, stdout=subprocess.DEVNULL)


def header(names):
    return ["| | thesis (its figures) | " + " | ".join(f"dfg {n}" for n in names) + " |",
            "|---|---|" + "---|" * len(names)]


def assisted_table(found):
    from assisted import SCENES, TARGET  # noqa: E402
    lines = header([n for n, _ in found])
    for label, _, thesis in SCENES:
        cells = []
        for _, r in found:
            o = r["obstacles"].get(label)
            cells.append("-" if not o else
                         f"{100 * o['strict'] / o['n']:.0f}% ({100 * o['tolerant'] / o['n']:.0f}%); "
                         f"FP {o['fp']}, missed {o['miss']}")
        lines.append(f"| {label} (target {TARGET[label]}%) | {thesis}% | " + " | ".join(cells) + " |")
    return lines + ["", "Success strict (stop at <= 2.0 m; tolerant <= 2.5 m in brackets); FP: stops "
                    "farther than 2.5 m; missed: no stop or a contact. Ten seeds per obstacle."]


def response_table(found):
    from response_time import THESIS, THESIS_FP  # noqa: E402
    lines = header([n for n, _ in found])
    # the thesis' B_min rows, and those the variants measured besides (the depth filter's 0.1 mm)
    bmins = sorted(set(THESIS) | {float(b) for _, r in found for b in r["bmin"]})
    for b in bmins:
        th = THESIS.get(b)
        cells = []
        for _, r in found:
            o = r["bmin"].get(str(b)) or r["bmin"].get(f"{b:g}")
            cells.append("-" if not o else
                         f"median {o['median']:.2f} s, average {o['average']:.2f} s; detected "
                         f"{o['detected']}/{o['n']}; FP {o['fp']} in {o['fp_runs']} runs; "
                         f"first hit on the face: {o['face_median']:.2f} s ({o['face_runs']} runs)")
        thesis = f"average {sum(th) / len(th):.2f} s; 5/5; FP {THESIS_FP[b]}" if th else "-"
        lines.append(f"| B_min {b:g} m | {thesis} | " + " | ".join(cells) + " |")
    return lines + ["", "Wide up-and-down motion "
                    f"({os.path.join(os.path.dirname(names.RESPONSE), names.WIDE_RESPONSE_SCENE)}), five seeds "
                    "per B_min; target: below 1.0 s at B_min 0.2 m."]


def autonomous_table(found):
    lines = header([n for n, _ in found])
    lines.append("| flights past the pylons without collision | 6/6 | " + " | ".join(
        f"{r['success']}/{r['n']} ({r['collided']} with a collision)" for _, r in found) + " |")
    lines.append("| IMU position RMS error (median over flights) | - | " + " | ".join(
        f"{r['rms']:.2f} m" for _, r in found) + " |")
    return lines


def tables():
    for exp, make in (("assisted", assisted_table), ("response", response_table),
                      ("autonomous", autonomous_table)):
        found = [(v[0], r) for v in VARIANTS if (r := result(exp, v[1]))]
        lines = make(found) if found else ["*(no variant measured yet)*"]
        lines += [""] + [f"- **{v[0]}**: {v[2]}" for v in VARIANTS if any(v[0] == f for f, _ in found)]
        with open(os.path.join(common.TABLES, f"variants_{exp}.md"), "w") as f:
            f.write("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="+", default=[v[0] for v in VARIANTS], choices=[v[0] for v in VARIANTS],
                    help="variant names")
    ap.add_argument("--experiments", nargs="+", default=list(EXPERIMENTS), choices=list(EXPERIMENTS))
    ap.add_argument("--tables", action="store_true", help="only rebuild the comparison tables")
    common.add_jobs_argument(ap)
    a = ap.parse_args()
    if not a.tables:
        for v in VARIANTS:
            if v[0] in a.only:
                for exp in a.experiments:
                    run(exp, v[1], a.jobs, v[3] if len(v) > 3 else None)
    tables()


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Experiment 7: map quality in the simulator (docs/evaluation.md).

graphs/eval_map_quality.yaml flies the assisted flight of experiment 5 with the simulator's true
depth images and a map_quality node (nodes/map_quality): the truth is the same OctoMap filled
from the true depth at the true poses. For every map, inside the map's volume of interest and
without the ground: the share of the truly occupied cells the map marks occupied (recall) and
the share of the map's occupied cells that are truly free, each also with a one-cell tolerance.
Summed over every map of every flight, per obstacle and variant (the thesis configuration and
the five_point variants of "Beyond the thesis").

    python3 tools/eval/map_quality.py                   # 3 obstacles x 5 seeds x 5 variants
    python3 tools/eval/map_quality.py --variants dense_vision   # one variant, the others kept
    python3 tools/eval/map_quality.py --variants dense_vision --set pipeline.depth.ambiguity_margin=0.1 --tag _amb01

Writes tools/eval/results/map_quality<tag>.md (+ .json) and docs/map_quality<tag>.png; --plot-only
redraws the plot and the table from the .json.
"""
import argparse
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import names  # noqa: E402

OBSTACLES = [("textured pylon", names.TEXTURED_PYLON), ("person", names.PERSON),
             ("weakly textured pylon", names.WEAK_PYLON)]
# (name, five_point refinement, graph): the thesis chain and its five_point variants, the
# depth-filter pipeline ("dense", no five-point stage) and the main graph's ("dense_vision": the
# depth filter with the IMU pose corrected by the camera) and, as a diagnostic, the main graph's
# depth filter and map on the simulator's true poses ("true_poses": the phantoms without drift)
VARIANTS = [("thesis", "five_point", names.MAP_QUALITY), ("imu", "none", names.MAP_QUALITY),
            ("anchored", "imu_anchored", names.MAP_QUALITY), ("dense", None, names.MAP_QUALITY_DENSE),
            ("dense_vision", None, names.MAP_QUALITY_DENSE_VISION),
            ("true_poses", None, names.MAP_QUALITY_TRUE_POSES)]
FIELDS = ["truth_occupied", "recalled", "recalled_tolerant", "map_occupied", "truly_free",
          "truly_free_tolerant", "unobserved"]


def plot(res, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    labels = list(res)
    variants = [v for v, _, _ in VARIANTS if all(v in res[lab] for lab in labels)]
    w = 0.8 / len(variants)
    for j, v in enumerate(variants):
        x = [i + (j - (len(variants) - 1) / 2) * w for i in range(len(labels))]
        share = lambda a, b: 100.0 * a / b if b else 0.0  # noqa: E731
        ax[0].bar(x, [share(res[l][v]["truly_free"], res[l][v]["map_occupied"]) for l in labels], w, label=v)
        ax[1].bar(x, [share(res[l][v]["recalled_tolerant"], res[l][v]["truth_occupied"]) for l in labels], w, label=v)
    ax[0].set_ylabel("map-occupied cells truly free [%]")
    ax[1].set_ylabel("truly occupied cells recalled, within one cell [%]")
    for a in ax:
        a.set_xticks(range(len(labels)))
        a.set_xticklabels(labels, fontsize=8)
        a.set_ylim(0, 100)
        a.grid(axis="y", alpha=0.3)
    ax[0].legend(fontsize=8, loc="lower right", framealpha=0.95)
    fig.suptitle("map quality over the assisted flights (volume of interest, ground left out)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--plot-only", action="store_true")
    ap.add_argument("--tag", default="", help="suffix of the output files (a configuration of one's own)")
    ap.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                    help="a parameter for every flight (dfg run --set), e.g. controller.baseline_axis_deg=90")
    ap.add_argument("--variants", nargs="+", choices=[v for v, _, _ in VARIANTS],
                    help="fly only these; the others' rows are kept from the last results (.json)")
    common.add_jobs_argument(ap)
    a = ap.parse_args()
    with common.FlightPool(a.jobs) as pool:
        evaluate(a, pool)


def evaluate(a, pool):
    chosen = [v for v in VARIANTS if not a.variants or v[0] in a.variants]
    flights = [] if a.plot_only else [(label, scene, vname, refinement, graph, s) for label, scene in OBSTACLES
                                      for vname, refinement, graph in chosen for s in a.seeds]
    path = lambda scene, vname, s: common.work(f"mq{a.tag}_{os.path.basename(scene)}_{vname}_{s}.csv")  # noqa: E731
    for label, scene, vname, refinement, graph, s in flights:
        sets = [names.param(names.SOURCE, "scene", scene), names.param(names.SOURCE, "seed", s),
                names.param(names.QUALITY, "file", path(scene, vname, s))]
        if refinement is not None:
            sets.append(names.param(names.FIVE_POINT, "refinement", refinement))
        pool.submit((scene, vname, s), graph, sets=sets + a.set)
    res = {}
    if a.plot_only or (a.variants and not a.tag):
        res = json.load(open(os.path.join(common.TABLES, f"map_quality{a.tag}.json")))
    bar = common.Progress(0 if a.plot_only else len(OBSTACLES) * len(a.seeds) * len(chosen), "map quality")
    for label, scene in ([] if a.plot_only else OBSTACLES):
        for vname, refinement, _ in chosen:
            tot = dict.fromkeys(FIELDS, 0)
            maps = 0
            for s in a.seeds:
                pool.result((scene, vname, s))
                with open(path(scene, vname, s)) as f:
                    for row in csv.DictReader(f):
                        maps += 1
                        for k in FIELDS:
                            tot[k] += int(row[k])
                bar.step(f"{label}, {vname}, seed {s}")
            res.setdefault(label, {})[vname] = dict(tot, maps=maps)
    pct = lambda a, b: "-" if b == 0 else f"{100 * a / b:.0f}%"  # noqa: E731
    lines = ["| obstacle | variant | maps | truly occupied cells (sum) | recall (within one cell) | "
             "map-occupied cells (sum) | truly free (no true surface within one cell) | unobserved |",
             "|---|---|---|---|---|---|---|---|"]
    for label, by in res.items():
        for vname, t in by.items():
            lines.append(f"| {label} | {vname} | {t['maps']} | {t['truth_occupied']} | "
                         f"{pct(t['recalled'], t['truth_occupied'])} ({pct(t['recalled_tolerant'], t['truth_occupied'])}) | "
                         f"{t['map_occupied']} | {pct(t['truly_free'], t['map_occupied'])} "
                         f"({pct(t['truly_free_tolerant'], t['map_occupied'])}) | {pct(t['unobserved'], t['map_occupied'])} |")
    lines += ["", f"Seeds {', '.join(map(str, a.seeds))}; every map of each assisted flight, inside its 5 m volume of "
              "interest (centred on the drone), the ground left out; cells of 0.1 m. Truth: the simulator's depth "
              "at the true poses, every 5th frame, every 8th pixel, up to 5 m (the map's max ray)."]
    if a.set:
        lines.append(f"Parameters for every flight: {' '.join('--set ' + x for x in a.set)}.")
    plot(res, common.out(f"map_quality{a.tag}.png"))
    common.write_result(f"map_quality{a.tag}", "\n".join(lines), res)


if __name__ == "__main__":
    main()

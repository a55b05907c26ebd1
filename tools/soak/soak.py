#!/usr/bin/env python3
"""Soak and overload runs of the thesis pipeline (docs/reliability.md).

Runs graphs/soak.yaml (the main job's nodes, queues and latencies down a 1 km corridor) with
`dfg run --metrics`, its resource_monitor and flight log, then checks and plots what the issue
asks for:

  * resident memory flat after warm-up (least-squares slope, growth), no descriptor or thread
    leak (counts at the end = counts after warm-up);
  * no queue beyond its depth (each input's high-water mark), drops counted per edge;
  * the map bounded (occupied cells, serialized size) and its age on arrival (the key-image
    latency) and at each collision check;
  * the controller never acting on a map older than its limit: at every check whose map was
    older than max_map_age_s the command of that tick is a hover.

    python3 tools/soak/soak.py                          # soak: 30 min of flight (~15-25 min here)
    python3 tools/soak/soak.py --name overload --minutes 3 --warmup 30 --period 5 --clock wall \\
        --set source.fps=30 --set pipeline.gate.min_baseline=0.02  # key images faster than the pipeline

Writes docs/<name>.png, tools/soak/results/<name>.json and <name>.md (the table of
docs/reliability.md); exits 1 when a check fails.
"""
import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "eval"))
import common  # noqa: E402
import names  # noqa: E402

RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")
MAX_MAP_AGE_S = 3.0  # the controller's max_map_age_s default (nodes/controller/README.md)


def read_monitor(path):
    rows = []
    if not os.path.exists(path):
        return rows
    with open(path) as f:
        next(f, None)
        for line in f:
            p = line.strip().split(",")
            if len(p) == 7:
                rows.append([float(v) for v in p])
    return rows  # clock_s, wall_s, rss_kb, rss_peak_kb, vm_kb, fds, threads


def slope(xs, ys):
    n = len(xs)
    if n < 2:
        return 0.0
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0


def run(a, work):
    mon, log, met = (os.path.join(work, f) for f in ("monitor.csv", "flight.csv", "metrics.json"))
    for f in (mon, log, met):
        if os.path.exists(f):
            os.remove(f)
    duration = a.minutes * 60
    cmd = [common.DFG, "run", a.graph, "--quiet", "--metrics", met,
           "--set", names.param(names.SOURCE, "duration", duration), "--set", names.param(names.MONITOR, "file", mon),
           "--set", names.param(names.LOG, "file", log), "--set", names.param(names.MONITOR, "period_s", a.period)]
    if a.clock:
        cmd += ["--clock", a.clock]
    for s in a.set:
        cmd += ["--set", s]
    bar = common.Progress(duration, f"{a.name}: flight seconds")
    t0 = time.time()
    with open(os.path.join(work, "run.log"), "w") as out:
        p = subprocess.Popen(cmd, cwd=common.REPO, stdout=out, stderr=subprocess.STDOUT)
        while p.poll() is None:
            time.sleep(2)
            rows = read_monitor(mon)
            if rows:
                bar.done = min(duration - 1, int(rows[-1][0]))
                bar.show(f"rss {rows[-1][2] / 1024:.0f} MB")
    bar.done = duration - 1
    bar.step("done")
    wall = time.time() - t0
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}); see {work}/run.log")
    return cmd, wall, read_monitor(mon), common.read_flight_csv(log), common.parse_metrics(met)


def analyse(a, cmd, wall, mon, flight, metrics):
    duration = a.minutes * 60
    warm = min(a.warmup, duration / 3)
    after = [r for r in mon if r[0] >= warm]
    checks, failures = {}, []

    # memory, descriptors, threads after warm-up
    t = [r[0] for r in after]
    rss = [r[2] / 1024 for r in after]
    rss_slope = slope(t, rss) * 600  # MB per 10 min
    rss_growth = (max(rss[-max(1, len(rss) // 10):]) - rss[0]) if rss else float("nan")
    checks["rss_mb_at_warmup"] = rss[0] if rss else None
    checks["rss_mb_max"] = max(r[2] for r in mon) / 1024 if mon else None
    checks["rss_mb_end"] = rss[-1] if rss else None
    checks["rss_slope_mb_per_10min"] = rss_slope
    checks["rss_growth_mb"] = rss_growth
    if not rss:
        failures.append("no resource samples after warm-up")
    elif rss_growth > max(a.rss_tolerance_mb, 0.05 * rss[0]):
        failures.append(f"resident memory grew {rss_growth:.1f} MB after warm-up "
                        f"({rss[0]:.1f} -> {rss[-1]:.1f} MB, slope {rss_slope:.2f} MB/10 min)")
    for name, col in (("fds", 5), ("threads", 6)):
        vals = [int(r[col]) for r in after]
        checks[f"{name}_at_warmup"], checks[f"{name}_max"] = (vals[0], max(vals)) if vals else (None, None)
        checks[f"{name}_end"] = vals[-1] if vals else None
        if vals and max(vals) > vals[0]:
            failures.append(f"{name}: {vals[0]} after warm-up, up to {max(vals)} later")

    # queues
    edges = []
    for n in metrics.nodes.values():
        for p in n.inputs:
            edges.append(dict(node=n.id, port=p["port"], received=p["received"],
                              dropped=p["dropped"], unmatched=p["unmatched"],
                              max_queued=p["max_queued"], depth=p["depth"], policy=p["policy"]))
            if p["policy"] != "latest" and p["depth"] > 0 and p["max_queued"] > p["depth"]:
                failures.append(f"{n.id}.{p['port']}: {p['max_queued']} queued, depth {p['depth']}")
    checks["edges"] = edges
    checks["node_errors"] = {n.id: n.errors for n in metrics.nodes.values() if n.errors}

    # map size and age
    maps = [r for r in flight if r[1] == "map"]
    occ = [(r[0], r[2][1], r[2][3] / 1024) for r in maps]
    latency = [r[2][0] for r in maps]
    checks["maps"] = len(maps)
    checks["map_latency_s"] = {q: common.pct(latency, v) for q, v in
                               (("p50", 0.5), ("p90", 0.9), ("p99", 0.99), ("max", 1.0))}
    late = [o for o in occ if o[0] >= warm]
    third = [o for o in late if o[0] >= warm + (duration - warm) * 2 / 3]
    mid = [o for o in late if warm + (duration - warm) / 3 <= o[0] < warm + (duration - warm) * 2 / 3]
    checks["map_occupied_max"] = max((o[1] for o in occ), default=0)
    checks["map_kb_max"] = max((o[2] for o in occ), default=0)
    if third and mid and max(o[2] for o in third) > 1.5 * max(o[2] for o in mid) + 64:
        failures.append(f"the map keeps growing: {max(o[2] for o in mid):.0f} kB in the middle third "
                        f"after warm-up, {max(o[2] for o in third):.0f} kB in the last")
    qs = [r for r in flight if r[1] == "check"]
    ages = [r[2][0] for r in qs if r[2][0] == r[2][0]]  # nan: empty map
    checks["checks"] = len(qs)
    checks["checks_on_empty_map"] = len(qs) - len(ages)
    checks["check_map_age_s"] = {q: common.pct(ages, v) for q, v in
                                 (("p50", 0.5), ("p90", 0.9), ("p99", 0.99), ("max", 1.0))}
    # the controller never acts on a map older than its limit
    cmds = {round(r[0], 6): r[2] for r in flight if r[1] == "cmd"}
    old = [r for r in qs if r[2][0] == r[2][0] and r[2][0] > MAX_MAP_AGE_S]
    acted = [r for r in old if round(r[0], 6) in cmds and cmds[round(r[0], 6)][4] != 1.0]
    checks["checks_on_old_map"] = len(old)
    checks["moved_on_old_map"] = len(acted)
    if acted:
        failures.append(f"{len(acted)} commands moved on a map older than {MAX_MAP_AGE_S} s "
                        f"(first at {acted[0][0]:.2f} s)")
    ctl = metrics.nodes.get(names.CONTROLLER)
    checks["controller_counters"] = {k: v for k, v in (ctl.counters if ctl else {}).items()
                                     if k.startswith("failsafe")}
    checks.update(name=a.name, graph=a.graph, command=" ".join(
        os.path.relpath(c, common.REPO) if c.startswith(common.REPO) else c for c in cmd),
        flight_s=duration, wall_s=wall, warmup_s=warm, failures=failures,
        stop_reason=metrics.stop_reason)
    return checks, occ


def plot(a, mon, occ, flight, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    m = [r[0] / 60 for r in mon]
    ax[0].plot(m, [r[2] / 1024 for r in mon], label="resident (RSS)")
    ax[0].set_ylabel("memory [MB]")
    ax0b = ax[0].twinx()
    ax0b.plot(m, [r[5] for r in mon], "g--", label="file descriptors")
    ax0b.plot(m, [r[6] for r in mon], "r:", label="threads")
    ax0b.set_ylabel("descriptors, threads")
    ax[0].legend(loc="lower left")
    ax0b.legend(loc="lower right")
    ax[0].axvline(min(a.warmup, a.minutes * 20) / 60, color="grey", lw=0.8)
    ax[1].plot([o[0] / 60 for o in occ], [o[1] for o in occ], label="occupied cells")
    ax[1].set_ylabel("occupied cells")
    ax1b = ax[1].twinx()
    ax1b.plot([o[0] / 60 for o in occ], [o[2] for o in occ], "m", lw=0.6, label="serialized map [kB]")
    ax1b.set_ylabel("map message [kB]")
    ax[1].legend(loc="upper left")
    ax1b.legend(loc="upper right")
    qs = [r for r in flight if r[1] == "check" and r[2][0] == r[2][0]]
    maps = [r for r in flight if r[1] == "map"]
    ax[2].plot([r[0] / 60 for r in qs], [r[2][0] for r in qs], ".", ms=1, label="map age at each check")
    ax[2].plot([r[0] / 60 for r in maps], [r[2][0] for r in maps], "k.", ms=2,
               label="map age on arrival (key-image latency)")
    ax[2].axhline(MAX_MAP_AGE_S, color="r", lw=0.8, label="controller limit (max_map_age_s)")
    ax[2].set_ylabel("age [s]")
    ax[2].set_xlabel("flight time [min]")
    ax[2].legend(loc="upper right", fontsize=8)
    fig.suptitle(f"{a.name}: {a.minutes:g} min of flight ({a.clock or 'deterministic'} clock)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def table(c):
    pct = lambda d: f"{d['p50']:.2f} / {d['p90']:.2f} / {d['p99']:.2f} / {d['max']:.2f}"  # noqa: E731
    lines = [f"| | {c['name']} |", "|---|---|",
             f"| flight, wall time | {c['flight_s'] / 60:.0f} min in {c['wall_s'] / 60:.1f} min |",
             f"| resident memory after warm-up ({c['warmup_s']:.0f} s), end, max | "
             f"{c['rss_mb_at_warmup']:.1f}, {c['rss_mb_end']:.1f}, {c['rss_mb_max']:.1f} MB |",
             f"| memory slope after warm-up | {c['rss_slope_mb_per_10min']:+.2f} MB per 10 min |",
             f"| file descriptors after warm-up / max / end | {c['fds_at_warmup']} / {c['fds_max']} / {c['fds_end']} |",
             f"| threads after warm-up / max / end | {c['threads_at_warmup']} / {c['threads_max']} / {c['threads_end']} |",
             f"| maps; largest (occupied cells, serialized) | {c['maps']}; {c['map_occupied_max']:.0f}, {c['map_kb_max']:.0f} kB |",
             f"| key-image latency (map age on arrival) p50/p90/p99/max | {pct(c['map_latency_s'])} s |",
             f"| map age at the checks p50/p90/p99/max | {pct(c['check_map_age_s'])} s |",
             f"| checks; on an empty map; on a map older than {MAX_MAP_AGE_S:g} s; moved then | "
             f"{c['checks']}; {c['checks_on_empty_map']}; {c['checks_on_old_map']}; {c['moved_on_old_map']} |",
             f"| controller fail-safes | {', '.join(f'{k} {v}' for k, v in c['controller_counters'].items()) or 'none'} |"]
    drops = [e for e in c["edges"] if e["dropped"] or e["unmatched"]]
    lines.append("| drops per edge (dropped of received, high-water mark / depth) | " +
                 ("; ".join(f"{e['node']}.{e['port']} {e['dropped'] + e['unmatched']} of {e['received']} "
                            f"({e['max_queued']}/{e['depth']})" for e in drops) or "none") + " |")
    deepest = max((e for e in c["edges"] if e["policy"] != "latest"),
                  key=lambda e: e["max_queued"] / max(1, e["depth"]), default=None)
    if deepest:
        lines.append(f"| fullest queue (high-water mark / depth) | {deepest['node']}.{deepest['port']} "
                     f"{deepest['max_queued']}/{deepest['depth']} ({deepest['policy']}) |")
    lines.append(f"| checks failed | {'; '.join(c['failures']) or 'none'} |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--name", default="soak")
    ap.add_argument("--graph", default=names.SOAK)
    ap.add_argument("--minutes", type=float, default=30.0, help="flight time")
    ap.add_argument("--warmup", type=float, default=300.0, help="warm-up (s of flight; at most a third)")
    ap.add_argument("--period", type=float, default=10.0, help="resource sampling period (s of flight)")
    ap.add_argument("--clock", default="", help="wall or deterministic (the graph's: deterministic)")
    ap.add_argument("--set", action="append", default=[], help="graph parameter, as dfg run --set")
    ap.add_argument("--rss-tolerance-mb", type=float, default=8.0,
                    help="growth after warm-up allowed (or 5%% of the memory then, the larger)")
    a = ap.parse_args()
    work = common.work(a.name)
    os.makedirs(work, exist_ok=True)
    os.makedirs(RESULTS, exist_ok=True)
    cmd, wall, mon, flight, metrics = run(a, work)
    # Flight time from the first sample (the monitor's start()): on the wall clock the stamps are
    # epoch times, on the deterministic clock they start at 0.
    t0 = mon[0][0] if mon else 0.0
    mon = [[r[0] - t0] + r[1:] for r in mon]
    flight = [(r[0] - t0,) + tuple(r[1:]) for r in flight]
    c, occ = analyse(a, cmd, wall, mon, flight, metrics)
    plot(a, mon, occ, flight, common.out(f"{a.name}.png"))
    with open(os.path.join(RESULTS, f"{a.name}.json"), "w") as f:
        json.dump(c, f, indent=1)
    with open(os.path.join(RESULTS, f"{a.name}.md"), "w") as f:
        f.write(table(c))
    sys.stdout.write(table(c))
    if c["failures"]:
        sys.exit(1)


if __name__ == "__main__":
    main()

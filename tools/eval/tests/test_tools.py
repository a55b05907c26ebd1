"""The experiments' own parsing and statistics, on small hand-made inputs with known answers."""
import json
import math
import os

import numpy as np
import pytest

import assisted
import autonomous
import common
import drift
import latency
import localization
import mcap_writer as w
import names
import response_time
import soak
import stage_times
import throughput
from test_mcap_lite import chunk_compressions


def rot_z(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)


def pose(R, t, stamp=0.0):
    return {"R": R, "t": t, "stamp": stamp}


def test_relative_motion_and_its_errors():
    p1, p2 = pose(rot_z(90), (1.0, 0.0, 0.0)), pose(rot_z(120), (1.0, 2.0, 0.0))
    R, c = localization.relative(p1, p2)
    np.testing.assert_allclose(R, np.array(rot_z(30)).reshape(3, 3), atol=1e-12)
    np.testing.assert_allclose(c, [2.0, 0.0, 0.0], atol=1e-12)  # +y in world is +x of camera 1
    # an estimate 5 deg off in rotation, its baseline 90 deg off in direction, same length
    est = (np.array(rot_z(35)).reshape(3, 3), np.array([0.0, 2.0, 0.0]))
    e = localization.errors(est, (R, c))
    assert e["rot"] == pytest.approx(5.0) and e["dir"] == pytest.approx(90.0)
    assert e["baseline"] == pytest.approx(2.0) and e["trans"] == pytest.approx(math.sqrt(8))
    assert e["trans_pct"] == pytest.approx(100 * math.sqrt(8) / 2)
    assert localization.angle(np.eye(3)) == 0.0
    assert localization.angle(np.array(rot_z(180)).reshape(3, 3)) == pytest.approx(180.0)
    assert all(isinstance(v, float) for v in e.values())  # JSON-ready


def test_trajectory_rms_and_nearest():
    truth = {0.0: pose(rot_z(0), (0.0, 0.0, 0.0)), 1.0: pose(rot_z(0), (1.0, 0.0, 0.0))}
    est = {0.0: pose(rot_z(3), (0.0, 0.3, 0.0)), 1.0: pose(rot_z(-4), (1.4, 0.0, 0.0)),
           5.0: pose(rot_z(0), (9.0, 9.0, 9.0))}  # no truth within the tolerance: left out
    t = localization.trajectory(est, truth, 1e-6)
    assert t["samples"] == 2
    assert t["rms_trans"] == pytest.approx(math.sqrt((0.09 + 0.16) / 2))
    assert t["rms_rot"] == pytest.approx(math.sqrt((9 + 16) / 2))
    assert math.isnan(localization.trajectory({}, truth, 1e-6)["rms_trans"])
    ts = sorted(truth)
    assert localization.nearest(ts, truth, 0.9999995, 1e-6) is truth[1.0]
    assert localization.nearest(ts, truth, 0.5, 1e-6) is None


def test_localization_analyse_on_a_recording(tmp_path):
    s = 1_000_000_000
    recs = w.schema(1, "dfg::msg::Pose") + w.schema(2, "dfg::msg::RelativePose")
    recs += w.channel(1, 1, names.GROUND_TRUTH) + w.channel(2, 1, names.INTEGRATED_POSE)
    recs += w.channel(3, 2, names.RELATIVE_POSE)
    truth = [(rot_z(0), (0.0, 0.0, 0.0)), (rot_z(10), (0.0, 0.2, 0.0))]
    for k, (R, t) in enumerate(truth):
        recs += w.message(1, k, k * s, w.pose_payload(k * s, k, R, t))
        recs += w.message(2, k, k * s, w.pose_payload(k * s, k, R, (t[0] + 0.01, t[1], t[2])))
    c = w.Cdr().put("q", s).put("Q", 0)
    w.pose(c, 0, 0, *truth[0])
    w.pose(c, s, 1, rot_z(12), (0.0, 0.2, 0.0))  # refined: 2 deg off
    w.pose(c, s, 1, rot_z(10), (0.0, 0.22, 0.0))  # the IMU prior: 0.02 m off
    c.boolean(True).put("i", 42).put("I", 0).put("I", 0)  # refined, inliers, no mask, no matches
    recs += w.message(3, 0, s, c.bytes())
    path = tmp_path / "loc.mcap"
    path.write_bytes(w.file(w.chunk(recs, "zstd")))
    rows, traj = localization.analyse(str(path), 1e-6)
    assert len(rows) == 1 and rows[0]["refined"]
    assert rows[0]["five_point"]["rot"] == pytest.approx(2.0)
    assert rows[0]["imu"]["rot"] == pytest.approx(0.0, abs=1e-6)
    assert rows[0]["imu"]["trans"] == pytest.approx(0.02)
    assert traj["samples"] == 2 and traj["rms_trans"] == pytest.approx(0.01)
    summ = localization.summary(rows, "five_point", "rot")
    assert summ["n"] == 1 and summ["median"] == pytest.approx(2.0)
    assert localization.summary(rows, "nothing", "rot")["n"] == 0


def test_drift_analyse_splits_vertical_and_horizontal(tmp_path):
    # truth at rest; the IMU estimate 0.3 m low (W's y is down) and 0.4 m to the side, the
    # altitude estimate only 0.4 m to the side, the vision estimate 0.1 m ahead (W's z)
    s = 1_000_000_000
    recs = w.schema(1, "dfg::msg::Pose")
    recs += w.channel(1, 1, drift.TRUTH) + w.channel(2, 1, "imu/pose") + w.channel(3, 1, "imu_altitude/pose")
    recs += w.channel(4, 1, "vision/pose")
    for k in range(3):
        recs += w.message(1, k, k * s, w.pose_payload(k * s, k, rot_z(0), (0.0, 0.0, 0.0)))
        recs += w.message(2, k, k * s, w.pose_payload(k * s, k, rot_z(0), (0.4, 0.3, 0.0)))
        recs += w.message(3, k, k * s, w.pose_payload(k * s, k, rot_z(0), (0.4, 0.0, 0.0)))
        recs += w.message(4, k, k * s, w.pose_payload(k * s, k, rot_z(0), (0.0, 0.0, 0.1)))
    path = tmp_path / "drift.mcap"
    path.write_bytes(w.file(w.chunk(recs, "zstd")))
    r = drift.analyse(str(path))
    imu, alt = r["IMU (thesis)"], r["IMU + altitude"]
    assert imu["rms_trans"] == pytest.approx(0.5) and imu["samples"] == 3
    assert imu["rms_vertical"] == pytest.approx(0.3) and imu["rms_horizontal"] == pytest.approx(0.4)
    assert alt["rms_vertical"] == pytest.approx(0.0) and alt["rms_horizontal"] == pytest.approx(0.4)
    vis = r["IMU + altitude + vision"]
    assert vis["rms_vertical"] == pytest.approx(0.0) and vis["rms_horizontal"] == pytest.approx(0.1)
    assert drift.fmt([3.0, 1.0, 2.0]) == "2.00 (1.00-3.00)"


def test_localization_on_a_fresh_zstd_recording(dfg, tmp_path):
    rec = str(tmp_path / "loc.mcap")
    dfg("run", names.LOCALIZATION, "--quiet", "--duration", "3", "--record", rec, "--edges", ",".join(localization.outputs(False)))
    assert set(chunk_compressions(rec)) == {"zstd"}  # as localization.py records
    rows, traj = localization.analyse(rec, 1e-6)
    assert traj["samples"] > 10
    assert 0 <= traj["rms_trans"] < 0.5 and 0 <= traj["rms_rot"] < 5.0  # 3 s of IMU integration
    for r in rows:
        assert r["imu"]["baseline"] > 0


def flight_csv(tmp_path, rows):
    p = tmp_path / "flight.csv"
    p.write_text("stamp_s,kind,x,y,z,a,b,c,text\n" + "".join(r + "\n" for r in rows))
    return str(p)


def test_response_time_analyse(tmp_path):
    csv = flight_csv(tmp_path, [
        "5.0,state,0.20,1,,,,,forward: HR 0.20 >= 0.10, median distance 4.00 m",  # before t0: FP
        "7.0,state,0.05,0,,,,,forward HR 0.05",  # below HR_max
        "8.5,state,0.50,1,,,,,hold: lateral HR 0.5",  # not a forward check
        "9.0,state,0.30,1,,,,,forward blocked (HR 0.30); median distance 3.10 m",  # t1, too far for the face
        "9.4,state,0.40,1,,,,,abort: forward, median distance 1.75 m",  # the face
    ])
    t1, fp, d1, t1_face = response_time.analyse(csv)
    assert (t1, fp, d1, t1_face) == (9.0, 1, 3.1, 9.4)
    assert response_time.analyse(flight_csv(tmp_path, ["9.0,state,0.0,0,,,,,forward: HR 0.00"])) == (
        None, 0, None, None)


def test_assisted_analyse(tmp_path):
    stop = assisted.analyse(flight_csv(tmp_path, [
        "1.0,clearance,3.0,0,,,,,", "2.0,clearance,1.8,0,,,,,",
        "2.1,state,0.3,2,,,,,hold_obstacle: obstacle towards forward: HR 0.30 >= 0.15, median distance 2.20 m",
        "3.0,state,0.3,2,,,,,hold_obstacle: again"]))
    assert stop == (2.1, 1.8, False, 2.2)
    crash = assisted.analyse(flight_csv(tmp_path, ["1.0,clearance,0.0,1,,,,,", "2.0,state,0,0,,,,,hold_obstacle: x"]))
    assert crash == (2.0, 0.0, True, None)
    assert assisted.analyse(flight_csv(tmp_path, ["1.0,clearance,2.0,0,,,,,"])) == (None, None, False, None)


def test_assisted_tally_counts_each_rule():
    flights = [(5.0, 1.5, False, 1.6),   # in the band
               (5.0, 0.4, False, 0.5),   # strict, not in the band
               (5.0, 2.3, False, 2.4),   # tolerant only
               (5.0, 3.0, False, 3.1),   # false positive
               (5.0, 1.3, True, 1.4),    # stopped, but touched: a miss
               (None, None, False, None)]  # never stopped
    r = assisted.tally(flights)
    assert (r["n"], r["strict"], r["tolerant"], r["fp"], r["miss"], r["band"]) == (6, 2, 3, 1, 2, 1)
    assert (r["clearance_min"], r["clearance_max"]) == (0.4, 3.0)
    assert r["hit_distance"] == assisted.common.median([1.6, 0.5, 2.4, 3.1])
    assert assisted.tally([(None, None, False, None)])["clearance_min"] is None


def test_assisted_scenes_of_ones_own():
    assert assisted.parse_scene("lamp post=scenes/assisted_lamp_post.yaml") == (
        "lamp post", "scenes/assisted_lamp_post.yaml", None)
    for bad in ("scenes/x.yaml", "=scenes/x.yaml", "x=", "x=scenes/x.txt"):
        with pytest.raises(SystemExit, match="LABEL=FILE"):
            assisted.parse_scene(bad)
    for label, scene, _ in assisted.SCENES:  # the thesis' four exist where the source finds them
        assert os.path.exists(os.path.join(common.REPO, "graphs", scene)), scene
    for scene in ("scenes/assisted_lamp_post.yaml", "scenes/assisted_fence.yaml", "scenes/assisted_cable.yaml"):
        assert os.path.exists(os.path.join(common.REPO, "graphs", scene)), scene


def test_autonomous_flight_summary():
    text = ("[info] [log] flight: 60.0 s, 1 collision(s) (first: 'pylon 2'), smallest clearance -0.05 m, "
            "path 6.41 m, final position W (0.10, -0.20, 3.00) (x right, y down, z forward), "
            "IMU position RMS error 0.12 m\n")
    assert autonomous.flight_summary(text) == dict(seconds=60.0, collisions=1, what=" (first: 'pylon 2')",
                                                   clearance=-0.05, path=6.41, rms=0.12)
    assert autonomous.flight_summary("no summary") is None


def test_autonomous_time_to_pass():
    rows = [(0.0, "truth", [0.0, 0.0, 0.0], ""), (1.0, "estimate", [0.0, 0.0, 3.0], ""),
            (2.0, "truth", [0.1, 0.0, 2.6], ""), (3.0, "truth", [0.1, 0.0, 2.7], "")]
    assert autonomous.time_to_pass(rows) == 3.0  # the estimate does not count, 2.6 is not beyond
    assert autonomous.time_to_pass(rows[:3]) is None
    assert autonomous.median_time([20.0, None, 18.0]) == 20.0
    assert autonomous.median_time([20.0, None, None, 18.0]) is None
    assert autonomous.median_time([18.0, 20.0]) == 19.0
    assert autonomous.median_time([]) is None


def test_stage_durations(tmp_path):
    ev = lambda name, ts, dur: {"ph": "X", "name": name, "ts": ts, "dur": dur}  # noqa: E731
    gate, sift, mp = names.GATE, names.SIFT, names.MAP
    trace = [ev(f"{gate}:image", 0, 100), ev(f"{gate}:pose", 1000, 5000), ev(f"{gate}:image", 7000, 50),
             ev(f"{sift}:key_image", 7000, 300000),  # the gate:pose span ended 1 ms before: 5 ms
             ev(f"{sift}:key_image", 900000, 1000),  # no gate span within 20 ms before: none
             ev(f"{mp}:cloud", 0, 2000), {"ph": "M", "name": "x"}]
    p = tmp_path / "t.json"
    p.write_text(json.dumps({"traceEvents": trace}))
    d = stage_times.stage_durations(str(p))
    assert d["baseline check + undistortion (gate)"] == [0.005]
    assert d["SIFT extraction"] == [0.3, 0.001]
    assert d["map crop + ray insertion"] == [0.002] and d["matching"] == []
    assert d["_non_key_gate"] == pytest.approx([0.0001, 0.00005])


def test_throughput_rows_and_table(tmp_path):
    node = lambda i, ins=(), outs=(), counters=None: {  # noqa: E731
        "id": i, "type": i, "callbacks": 1, "errors": 0, "time_ns": {}, "counters": counters or {},
        "inputs": [{"port": "in", "received": r, "dropped": d, "unmatched": 0, "left_at_stop": 0,
                    "max_queued": 1, "depth": 2, "policy": "drop_oldest"} for r, d in ins],
        "outputs": [{"port": "out", "published": o} for o in outs]}
    doc = {"ok": True, "error": "", "stop_reason": "duration reached", "wall_seconds": 10.0, "end_time_ns": 0,
           "nodes": [node(names.SOURCE, outs=[300], counters={"timer_overrun": 7}),
                     node(names.GATE, [(300, 0)], [50]), node(names.SIFT, [(50, 10)], [40]),
                     node(names.MATCHER, [(40, 0)], [39]), node(names.BPA, [(30, 0)], [30]),
                     node(names.MAP, [(30, 0)], [20])]}
    p = tmp_path / "m.json"
    p.write_text(json.dumps(doc))
    r = throughput.row(1, common.parse_metrics(str(p)))
    assert (r.seconds, r.offered, r.processed, r.features, r.matches, r.clouds_in, r.maps, r.frames,
            r.timer_overruns, r.drops) == (10.0, 50, 40, 40, 39, 30, 20, 300, 7, f"{names.SIFT} 10")
    args = type("A", (), dict(bmin=0.02, fps=30.0, duration=10.0))
    table = throughput.table(args, r, r, 1.5)
    assert "| key images processed by SIFT / s | ~2 | >6 | **4.0** | **4.0** |" in table
    assert f"| drops (node: count) | - | - | {names.SIFT} 10 | {names.SIFT} 10 |" in table
    assert "| simulator timer overruns (frames late) | - | - | 7 | 7 |" in table


def test_latency_reads_the_observed_distributions(tmp_path):
    def run(path, to_map, to_command):
        node = lambda i, observed: {  # noqa: E731
            "id": i, "type": i, "callbacks": 1, "errors": 0, "time_ns": {}, "counters": {},
            "inputs": [], "outputs": [], "observed": observed}
        dist = lambda n, p50, p99: {"count": n, "p50_ns": p50, "p90_ns": p50, "p99_ns": p99,  # noqa: E731
                                    "max_ns": p99}
        doc = {"ok": True, "error": "", "stop_reason": "duration reached", "wall_seconds": 60.0,
               "end_time_ns": 0, "nodes": [node(names.MAP, {"capture_to_map": dist(*to_map)}),
                                           node(names.CONTROLLER, {"capture_to_command": dist(*to_command)}),
                                           node(names.SOURCE, {})]}
        path.write_text(json.dumps(doc))
        return common.Run(text="", wall=60.0, metrics=common.parse_metrics(str(path)))
    runs = [run(tmp_path / "a.json", (40, 40e6, 66e6), (15, 790e6, 1074e6)),
            run(tmp_path / "b.json", (50, 41e6, 70e6), (17, 990e6, 1090e6))]
    row = latency.summarise(runs)
    assert row["capture_to_map"]["count"] == 90 and row["capture_to_command"]["count"] == 32
    assert row["capture_to_command"]["p99_ns"] == [1074e6, 1090e6]
    args = type("A", (), dict(runs=2, duration=60.0, assisted_duration=30.0))
    table = latency.table(args, [row] * len(latency.CONFIGS))
    assert "| main job | depth filter, visual correction | look_first | 90 | 40-41 / 66-70 | 32 | 790-990 / **1074-1090** / 1074-1090 |" in table
    # a run whose node observed nothing says so, naming the node and what it has
    with pytest.raises(KeyError, match="observed no 'capture_to_command'"):
        latency.observed(runs[0].metrics, names.SOURCE, "capture_to_command")
    # metrics from before Context::observe have no "observed": an empty one, not an error
    old = json.loads((tmp_path / "a.json").read_text())
    for n in old["nodes"]:
        del n["observed"]
    (tmp_path / "old.json").write_text(json.dumps(old))
    assert common.parse_metrics(str(tmp_path / "old.json")).node(names.MAP).observed == {}


def test_soak_slope_and_monitor(tmp_path):
    assert soak.slope([0, 1, 2, 3], [1, 3, 5, 7]) == pytest.approx(2.0)
    assert soak.slope([1], [5]) == 0.0 and soak.slope([2, 2], [1, 5]) == 0.0
    p = tmp_path / "mon.csv"
    p.write_text("clock_s,wall_s,rss_kb,rss_peak_kb,vm_kb,fds,threads\n0,0,1024,1024,4096,10,5\nbad line\n")
    assert soak.read_monitor(str(p)) == [[0.0, 0.0, 1024.0, 1024.0, 4096.0, 10.0, 5.0]]
    assert soak.read_monitor(str(tmp_path / "missing.csv")) == []


def test_variant_graph_names():
    assert names.variant(names.THESIS, "_imu") == os.path.join(os.path.dirname(names.THESIS), "thesis_imu.yaml")
    assert names.variant(names.THESIS, "") == names.THESIS
    with pytest.raises(ValueError):
        names.variant("graphs/x.yml", "_imu")

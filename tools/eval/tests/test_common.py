"""common: the metrics JSON, run_dfg, write_result, the statistics and the flight log reader."""
import json
import math
import os
import re
import stat

import pytest

import common
from conftest import DATA


def metrics_doc(**over):
    d = {"graph": "g", "ok": True, "error": "", "stop_reason": "sources finished", "wall_seconds": 2.5,
         "end_time_ns": 123, "nodes": [
             {"id": "src", "type": "counter", "callbacks": 4, "errors": 0,
              "time_ns": {"p50": 1, "p90": 2, "p99": 3, "max": 4, "total": 9},
              "inputs": [], "outputs": [{"port": "out", "published": 10}], "counters": {"timer_overrun": 2}},
             {"id": "sink", "type": "printer", "callbacks": 7, "errors": 1,
              "time_ns": {"p50": 1, "p90": 2, "p99": 3, "max": 4, "total": 9},
              "inputs": [{"port": "a", "received": 10, "dropped": 2, "unmatched": 1, "left_at_stop": 1,
                          "max_queued": 3, "depth": 2, "policy": "drop_oldest"},
                         {"port": "b", "received": 5, "dropped": 0, "unmatched": 0, "left_at_stop": 0,
                          "max_queued": 1, "depth": 1, "policy": "latest"}],
              "outputs": [{"port": "x", "published": 3}, {"port": "y", "published": 4}], "counters": {}}]}
    d.update(over)
    return d


def write_json(tmp_path, doc, name="m.json"):
    p = tmp_path / name
    p.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return str(p)


def test_parse_metrics_sums_ports_like_the_printed_table(tmp_path):
    m = common.parse_metrics(write_json(tmp_path, metrics_doc()))
    assert (m.ok, m.stop_reason, m.wall_seconds, m.end_time_ns) == (True, "sources finished", 2.5, 123)
    assert list(m.nodes) == ["src", "sink"]
    sink = m.node("sink")
    assert (sink.type, sink.received, sink.published, sink.drops, sink.errors, sink.callbacks) == (
        "printer", 15, 7, 4, 1, 7)
    assert m.node("src").counters == {"timer_overrun": 2}
    assert sink.inputs[0]["max_queued"] == 3
    with pytest.raises(KeyError, match="no node 'gate'.*src, sink"):
        m.node("gate")


@pytest.mark.parametrize("doc", ["{not json", "[]", json.dumps(metrics_doc(nodes=[{"id": "x"}])),
                                 json.dumps({k: v for k, v in metrics_doc().items() if k != "wall_seconds"})])
def test_parse_metrics_refuses_other_files(tmp_path, doc):
    path = write_json(tmp_path, doc)
    with pytest.raises(ValueError, match="not the metrics of a dfg run"):
        common.parse_metrics(path)


def table_rows(text):
    """node -> (type, in, out, drops, errors) from the table dfg prints at exit."""
    rows, started = {}, False
    for line in text.splitlines():
        if line.startswith("node ") and " type " in line:
            started = True
        elif started and (r := re.match(r"^(\S+)\s+(\S+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+", line)):
            rows[r.group(1)] = (r.group(2),) + tuple(int(r.group(k)) for k in range(3, 7))
    return rows


def check_demo_metrics(m):
    assert m.ok and m.stop_reason == "sources finished"
    assert m.node("counter").published == 50 and m.node("double").received == 50
    assert m.node("add").published == m.node("total").received
    assert m.node("slow").received == 50


def test_committed_metrics_of_the_demo():
    # written by: dfg run graphs/examples/demo.yaml --metrics demo.metrics.json
    check_demo_metrics(common.parse_metrics(os.path.join(DATA, "demo.metrics.json")))


def test_metrics_of_a_fresh_run_agree_with_the_printed_table(dfg, tmp_path):
    met = str(tmp_path / "demo.metrics.json")
    text = dfg("run", "graphs/examples/demo.yaml", "--metrics", met)
    m = common.parse_metrics(met)
    check_demo_metrics(m)
    rows = table_rows(text)
    assert set(rows) == set(m.nodes)
    for k, n in m.nodes.items():
        assert rows[k] == (n.type, n.received, n.published, n.drops, n.errors)


def fake_dfg(tmp_path, monkeypatch, rc=0):
    """A stand-in dfg that writes the metrics file it is given and prints its arguments."""
    src = write_json(tmp_path, metrics_doc(), "src.json")
    script = tmp_path / "dfg"
    script.write_text(f"""#!/bin/sh
echo "args: $*"
while [ $# -gt 0 ]; do [ "$1" = --metrics ] && cp {src} "$2"; shift; done
exit {rc}
""")
    script.chmod(script.stat().st_mode | stat.S_IXUSR)
    monkeypatch.setattr(common, "DFG", str(script))
    monkeypatch.setattr(common, "WORK", str(tmp_path / "work"))


def test_run_dfg_passes_metrics_and_returns_them(tmp_path, monkeypatch):
    fake_dfg(tmp_path, monkeypatch)
    log = common.work("x.log")
    run = common.run_dfg("graphs/g.yaml", sets=["a.b=1"], clock="wall", workers=2, duration=3, log=log)
    assert run.metrics.node("sink").drops == 4 and run.wall >= 0
    assert f"run graphs/g.yaml --metrics {common.metrics_path(log)} --set a.b=1 --clock wall --workers 2 " \
           "--duration 3" in run.text
    assert os.path.exists(common.metrics_path(log)) and common.metrics_path(log).endswith("x.metrics.json")
    assert open(log).read().startswith(common.DFG + " run graphs/g.yaml")


def test_run_dfg_without_a_log_keeps_flights_apart(tmp_path, monkeypatch):
    # Two flights at once without a log (FlightPool --jobs 2): each reads its own metrics, and
    # no metrics file is left behind. With one shared file name, one of them read the other's or
    # found none (FileNotFoundError in map_quality.py --jobs 2).
    src = write_json(tmp_path, metrics_doc(), "src.json")
    script = tmp_path / "dfg"
    script.write_text(f"""#!/bin/sh
met=""
while [ $# -gt 0 ]; do [ "$1" = --metrics ] && met="$2"; shift; done
sleep 0.2
cp {src} "$met"
sleep 0.2
exit 0
""")
    script.chmod(script.stat().st_mode | stat.S_IXUSR)
    monkeypatch.setattr(common, "DFG", str(script))
    monkeypatch.setattr(common, "WORK", str(tmp_path / "work"))
    with common.FlightPool(2) as pool:
        for k in range(4):
            pool.submit(k, "graphs/g.yaml")
        runs = [pool.result(k) for k in range(4)]
    assert all(r.metrics.node("sink").drops == 4 for r in runs)
    assert not [f for f in os.listdir(common.WORK) if f.endswith(".metrics.json")]


def test_run_dfg_raises_on_failure(tmp_path, monkeypatch):
    fake_dfg(tmp_path, monkeypatch, rc=3)
    with pytest.raises(RuntimeError, match=r"failed \(3\)"):
        common.run_dfg("graphs/g.yaml")


def test_write_result(tmp_path, capsys):
    common.write_result("exp_tag", "| a |\n|---|\n\n\n", {"x": [1, 2.5], "nan": float("nan")},
                        directory=str(tmp_path / "r"))
    assert (tmp_path / "r" / "exp_tag.md").read_text() == "| a |\n|---|\n"
    d = json.loads((tmp_path / "r" / "exp_tag.json").read_text())
    assert d["x"] == [1, 2.5] and math.isnan(d["nan"])
    assert "| a |" in capsys.readouterr().out


def test_median_and_percentiles():
    assert common.median([3, 1, 2]) == 2 and common.median([4, 1, 2, 3]) == 2.5
    assert math.isnan(common.median([])) and math.isnan(common.pct([], 0.5))
    xs = list(range(11))  # nearest rank on (n - 1) q
    assert [common.pct(xs, q) for q in (0, 0.25, 0.5, 0.9, 1.0)] == [0, 2, 5, 9, 10]
    assert common.pct([5, 1, 3], 0.5) == 3


def test_read_flight_csv(tmp_path):
    p = tmp_path / "f.csv"
    p.write_text("stamp_s,kind,x,y,z,a,b,c,text\n"
                 "1.500000,truth,1,2,3,,,,\n"
                 "2.000000,state,0.25,2,,,,,forward: HR 0.25, median distance 1.80 m\n"
                 "\n")
    rows = common.read_flight_csv(str(p))
    assert len(rows) == 2
    t, kind, nums, text = rows[0]
    assert (t, kind, nums[:3]) == (1.5, "truth", [1.0, 2.0, 3.0]) and all(math.isnan(v) for v in nums[3:])
    assert rows[1][3] == "forward: HR 0.25, median distance 1.80 m" and rows[1][2][:2] == [0.25, 2.0]


def test_load_trace(tmp_path):
    p = write_json(tmp_path, {"traceEvents": [{"ph": "X", "name": "a:b", "ts": 1, "dur": 2}, {"ph": "M"}]})
    assert common.load_trace(p) == [{"ph": "X", "name": "a:b", "ts": 1, "dur": 2}]


def test_flight_pool_runs_flights_at_once_and_returns_them_by_key():
    import threading
    both = threading.Barrier(2, timeout=10)  # broken (an error) unless two flights run at once

    def fly(graph, sets=()):
        both.wait()
        return f"{graph} {' '.join(sets)}"

    with common.FlightPool(2, run=fly) as pool:
        pool.submit("b", "g2", sets=["x=2"])
        pool.submit("a", "g1", sets=["x=1"])
        assert pool.result("a") == "g1 x=1"
        assert pool.result("b") == "g2 x=2"
        with pytest.raises(KeyError):
            pool.submit("a", "g1")


def test_flight_pool_raises_a_flights_error_and_refuses_zero_jobs():
    def fly(graph):
        if graph == "bad":
            raise RuntimeError("dfg run bad failed (1)")
        return graph

    with common.FlightPool(1, run=fly) as pool:
        pool.submit(1, "good")
        pool.submit(2, "bad")
        assert pool.result(1) == "good"
        with pytest.raises(RuntimeError, match="bad failed"):
            pool.result(2)
    with pytest.raises(ValueError, match="at least 1"):
        common.FlightPool(0)

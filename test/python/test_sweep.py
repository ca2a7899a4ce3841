"""Sweeps: 8 pendulum cases over E on a LocalCluster equal the cases run one by one; the same
through a scheduler and two workers started as separate processes (as on a cluster), also when
a worker is killed mid-sweep; a resumed sweep runs only the missing cases; any
concurrent.futures executor; the ancfdae sweep command line."""
import concurrent.futures
import concurrent.futures.process
import multiprocessing
import os
import signal
import subprocess
import sys
import threading
import time

import pandas as pd
import pytest

import ancfdae
from ancfdae.sweeps import cases, parse_values
from conftest import EXAMPLES, run_command

PENDULUM = os.path.join(EXAMPLES, "pendulum.json")
E_VALUES = [1e8, 2e8, 4e8, 8e8, 1.6e9, 3.2e9, 6.4e9, 1.28e10]
# The 12 s runs start at 2e8: the softest pendulum's planar swing is unstable out of plane, so
# over 12 s round-off (which differs between the element kernel's instruction sets) grows into
# a 3-D motion that the fixed step cannot follow.
SLOW_E_VALUES = [2 * E for E in E_VALUES]
RESULT_COLUMNS = ["tip_x", "tip_y", "tip_z", "final_time", "steps", "newton_iterations"]


def pendulum(t_end=0.5):
    return ancfdae.Model.from_json(PENDULUM).with_overrides({"analysis.t_end": t_end})


def one_by_one(model):
    rows = []
    for E in E_VALUES:
        r = ancfdae.run(model.with_overrides({"materials[0].E": E}))
        row = {"status": r.status, "final_time": r.summary["final_time"], "steps": r.summary["stats"]["steps"],
               "newton_iterations": r.summary["stats"]["newton_iterations"]}
        row.update(zip(r.columns["tip"], r.summary["probes"]["tip"]))
        rows.append(row)
    return pd.DataFrame(rows)


def assert_equal_to_one_by_one(table, expected):
    assert list(table["case"]) == list(range(len(E_VALUES)))
    assert list(table["materials[0].E"]) == E_VALUES
    assert (table["status"] == "success").all()
    for column in RESULT_COLUMNS:
        assert list(table[column]) == list(expected[column]), column  # bit for bit


def test_cases_of_a_grid_and_a_zip():
    assert cases({"a": [1, 2], "b": ["x", "y"]}) == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 2, "b": "x"},
                                                     {"a": 2, "b": "y"}]
    assert cases({"a": [1, 2], "b": ["x", "y"]}, "zip") == [{"a": 1, "b": "x"}, {"a": 2, "b": "y"}]
    with pytest.raises(ancfdae.BadInput, match="different numbers of values"):
        cases({"a": [1, 2], "b": [1]}, "zip")
    assert parse_values('1e8,[1,2,3],"a,b",hht') == [1e8, [1, 2, 3], "a,b", "hht"]


def test_a_local_sweep_equals_the_cases_run_one_by_one(tmp_path):
    model = pendulum()
    table = ancfdae.sweep(model, {"materials[0].E": E_VALUES}, workers=2, progress=False, out=tmp_path)
    assert_equal_to_one_by_one(table, one_by_one(model))
    assert len(set(table["worker"])) == 2
    on_disk = pd.read_csv(tmp_path / "sweep.csv", float_precision="round_trip")
    assert list(on_disk["tip_x"]) == list(table["tip_x"])
    for k in range(len(E_VALUES)):
        case = tmp_path / f"case_{k:04d}"
        assert {"model.json", "summary.json", "probes.csv", "trajectory.h5", "row.json"} <= set(os.listdir(case))
    assert ancfdae.Model.from_json(tmp_path / "case_0003" / "model.json").to_dict()["materials"][0]["E"] == 8e8


def test_bad_input_costs_no_run(tmp_path):
    with pytest.raises(ancfdae.BadInput, match=r"case 1 \{'materials\[0\].E': -1\}: .*materials\[0\].E"):
        ancfdae.sweep(pendulum(), {"materials[0].E": [1e8, -1]}, progress=False, out=tmp_path)
    assert not any(name.startswith("case_") for name in os.listdir(tmp_path))


def test_a_resumed_sweep_runs_only_the_missing_cases(tmp_path):
    model = pendulum()
    first = ancfdae.sweep(model, {"materials[0].E": E_VALUES}, workers=2, progress=False, out=tmp_path)
    stamps = {k: os.stat(tmp_path / f"case_{k:04d}" / "row.json").st_mtime_ns for k in range(8)}
    for k in (2, 5):
        os.remove(tmp_path / f"case_{k:04d}" / "row.json")
    # A case whose model changed since is run again too.
    (tmp_path / "case_0006" / "model.json").write_text("{}")
    time.sleep(0.01)
    again = ancfdae.sweep(model, {"materials[0].E": E_VALUES}, workers=2, progress=False, out=tmp_path)
    rerun = {k for k in range(8) if os.stat(tmp_path / f"case_{k:04d}" / "row.json").st_mtime_ns != stamps.get(k)}
    assert rerun == {2, 5, 6}
    for column in RESULT_COLUMNS:
        assert list(again[column]) == list(first[column])


def test_any_concurrent_futures_executor(tmp_path):
    model = pendulum()
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        table = ancfdae.sweep(model, {"materials[0].E": E_VALUES}, executor=pool, progress=False)
    assert_equal_to_one_by_one(table, one_by_one(model))


@pytest.fixture
def cluster(tmp_path):
    """A dask-scheduler and two dask-worker processes on 127.0.0.1, as on a cluster."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    scheduler_file = tmp_path / "scheduler.json"
    processes = [subprocess.Popen(["dask-scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                   "--scheduler-file", str(scheduler_file)], env=env,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        for _ in range(2):
            processes.append(subprocess.Popen(
                ["dask-worker", "--scheduler-file", str(scheduler_file), "--nworkers", "1", "--nthreads", "1",
                 "--host", "127.0.0.1", "--no-dashboard"], env=env, stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL))
        from distributed import Client
        client = Client(scheduler_file=str(scheduler_file), timeout=30)
        client.wait_for_workers(2, timeout=60)
        yield client
        client.close()
    finally:
        for p in reversed(processes):
            p.send_signal(signal.SIGTERM)
        for p in processes:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_sweep_through_a_scheduler_and_a_killed_worker(cluster, tmp_path):
    model = pendulum()
    expected = one_by_one(model)
    table = ancfdae.sweep(model, {"materials[0].E": E_VALUES}, client=cluster, progress=False)
    assert_equal_to_one_by_one(table, expected)
    assert len(set(table["worker"])) == 2

    # Longer cases; once a case has finished, kill the worker process running another one.
    slow = pendulum(t_end=12.0)
    killed = []
    pids = cluster.run(os.getpid)  # worker address -> process id

    def kill_one():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not killed:
            done = [d for d in os.listdir(tmp_path / "out")] if (tmp_path / "out").exists() else []
            finished = [d for d in done if os.path.exists(tmp_path / "out" / d / "row.json")]
            busy = [w for w, tasks in cluster.processing().items() if tasks]
            if finished and busy:
                pid = pids[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            time.sleep(0.05)

    killer = threading.Thread(target=kill_one)
    killer.start()
    table = ancfdae.sweep(slow, {"materials[0].E": SLOW_E_VALUES}, client=cluster, progress=False,
                          out=tmp_path / "out")
    killer.join()
    assert killed, "no worker was killed"
    assert list(table["case"]) == list(range(8))
    assert (table["status"] == "success").all(), table[["status", "reason"]]
    # The killed worker was replaced.
    cluster.wait_for_workers(2, timeout=60)
    assert killed[0] not in set(cluster.run(os.getpid).values())
    reference = ancfdae.run(slow.with_overrides({"materials[0].E": SLOW_E_VALUES[-1]}))
    assert table["tip_x"].iloc[-1] == reference.summary["probes"]["tip"][0]


def test_the_command_line(tmp_path, cluster):
    ok = run_command(["ancfdae", "sweep", PENDULUM, "--param", "materials[0].E=1e8,2e8", "--param",
                      "analysis.t_end=0.1,0.2", "--zip", "--out", str(tmp_path / "a"), "--workers", "2"])
    assert ok.returncode == 0, ok.stderr
    assert "sweep of 2 cases: 2 succeeded, 0 failed" in ok.stdout
    table = pd.read_csv(tmp_path / "a" / "sweep.csv")
    assert list(table["analysis.t_end"]) == [0.1, 0.2] and list(table["final_time"]) == [0.1, 0.2]

    address = cluster.scheduler.address
    some = run_command(["ancfdae", "sweep", PENDULUM, "--param", "analysis.max_steps=10,100000", "--param",
                        "analysis.t_end=0.1", "--out", str(tmp_path / "b"), "--scheduler", address])
    assert some.returncode == 3, some.stderr
    assert "1 succeeded, 1 failed" in some.stdout and "case 0 (analysis.max_steps = 10" in some.stdout
    table = pd.read_csv(tmp_path / "b" / "sweep.csv")
    assert list(table["status"]) == ["failed", "success"] and list(table["flag"]) == ["MAX_STEPS", "SUCCESS"]

    for args, message in [
        (["--param", "materials[0].E=1e8,,2"], "ancfdae: error: --param values '1e8,,2': an empty value\n"),
        (["--param", "materials[9].E=1"], "ancfdae: error: case 0 {'materials[9].E': 1}: " + PENDULUM +
         ": materials[9]: no such item (materials has 1)\n"),
        (["--param", "materials[0].E=1", "--workers", "0"], "ancfdae: error: --workers 0: must be >= 1\n"),
    ]:
        bad = run_command(["ancfdae", "sweep", PENDULUM, "--out", str(tmp_path / "c")] + args)
        assert bad.returncode == 2 and bad.stderr == message


class FlakyExecutor(concurrent.futures.ThreadPoolExecutor):
    """Fails the first `failures` attempts of case 3 as a dead worker would."""

    def __init__(self, failures):
        super().__init__(2)
        self.failures = failures
        self.attempts = 0

    def submit(self, fn, *args):
        if args[2] == 3 and self.attempts < self.failures:
            self.attempts += 1
            future = concurrent.futures.Future()
            future.set_exception(concurrent.futures.process.BrokenProcessPool("worker died"))
            return future
        return super().submit(fn, *args)


@pytest.mark.parametrize("retries,status", [(1, "success"), (0, "failed")])
def test_a_failed_case_is_retried_and_never_a_lost_row(retries, status):
    with FlakyExecutor(failures=1) as pool:
        table = ancfdae.sweep(pendulum(0.05), {"materials[0].E": E_VALUES}, executor=pool, retries=retries,
                              progress=False)
    assert list(table["case"]) == list(range(8))
    assert table["status"][3] == status and (table["status"].drop(3) == "success").all()
    if status == "failed":
        assert table["flag"][3] == "WORKER_LOST"
        assert table["reason"][3] == "no result in 1 attempt: BrokenProcessPool: worker died"


def test_the_example_sweep_script(tmp_path):
    script = os.path.join(EXAMPLES, "sweep_pendulum.py")
    r = subprocess.run([sys.executable, script, "--out", str(tmp_path), "--t-end", "0.1", "--workers", "2"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "tip.png").exists() and len(pd.read_csv(tmp_path / "sweep.csv")) == 8

"""HDF5 trajectories (outputs.hdf5, --hdf5): the file of a run equals its CSV and its states, a
killed run leaves a readable file with every sample flushed, a resumed run continues it, and
Result.from_hdf5 reads it."""
import json
import os
import signal
import subprocess
import time

import h5py
import numpy as np

import ancfdae
from conftest import EXAMPLES, executable, run_command

PENDULUM = os.path.join(EXAMPLES, "pendulum.json")


def csv_table(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def probe_table(f, rows=None):
    names = f["probes"].attrs["order"].split(",")
    return np.column_stack([f["t"][:rows]] + [f["probes"][n][:rows] for n in names])


def test_the_file_of_a_run_equals_its_csv_and_states(tmp_path):
    cli = run_command(["ancfdae", "run", PENDULUM, "--set", "outputs.hdf5=run.h5", "--set", "analysis.t_end=0.3",
                       "--out", str(tmp_path), "--quiet"])
    assert cli.returncode == 0, cli.stderr
    model = ancfdae.Model.from_json(PENDULUM).with_overrides({"analysis.t_end": 0.3})
    result = ancfdae.run(model, keep_state=True)
    with h5py.File(tmp_path / "run.h5", "r") as f:
        assert f.attrs["format"] == "ancfdae trajectory 1"
        assert np.array_equal(probe_table(f), csv_table(tmp_path / "probes.csv"))
        assert np.array_equal(f["q"][...], result.q) and np.array_equal(f["v"][...], result.v)
        assert np.array_equal(f["lambda"][...], result.lam)
        with open(tmp_path / "summary.json") as s:
            assert json.loads(f.attrs["summary"]) == json.load(s)
        assert json.loads(f.attrs["model"])["analysis"]["t_end"] == 0.3
        assert f["q"].compression == "gzip" and f["q"].chunks is not None
        assert f["probes/tip"].attrs["columns"] == "tip_x,tip_y,tip_z"
    lazy = ancfdae.Result.from_hdf5(tmp_path / "run.h5")
    with open(tmp_path / "summary.json") as s:
        assert lazy.status == "success" and lazy.summary == json.load(s)
    assert np.array_equal(lazy.t, result.t) and np.array_equal(lazy.probes["tip"], result.probes["tip"])
    assert np.array_equal(lazy.q, result.q) and lazy.columns == result.columns


def test_the_scenarios_write_their_models_probes(tmp_path):
    r = run_command(["pendulum", "--t-end", "0.2", "--csv", str(tmp_path / "p.csv"), "--hdf5",
                     str(tmp_path / "p.h5"), "--json", str(tmp_path / "p.json")])
    assert r.returncode == 0, r.stderr
    table = csv_table(tmp_path / "p.csv")
    with h5py.File(tmp_path / "p.h5", "r") as f:
        assert np.array_equal(f["t"][...], table[:, 0])
        assert np.array_equal(f["probes/tip"][...], table[:, 1:4])
        with open(tmp_path / "p.json") as s:
            assert json.loads(f.attrs["summary"]) == json.load(s)
    for scenario in ("slider_crank", "spin_up"):
        r = run_command([scenario, "--t-end", "0.05", "--hdf5", str(tmp_path / f"{scenario}.h5"), "--quiet"])
        assert r.returncode == 0, r.stderr
        with h5py.File(tmp_path / f"{scenario}.h5", "r") as f:
            assert f["t"].shape[0] >= 2 and f["q"].shape[0] == f["t"].shape[0]
    bad = run_command(["pendulum", "--hdf5", "-"])
    assert bad.returncode == 2 and "--hdf5 -: an HDF5 file must be a regular file" in bad.stderr


def test_a_killed_run_keeps_every_flushed_sample(tmp_path):
    out = tmp_path / "out"
    process = subprocess.Popen(
        [executable("ancfdae"), "run", PENDULUM, "--set", "outputs.hdf5=run.h5", "--set", "analysis.t_end=1000",
         "--set", "analysis.output_dt=0.002", "--out", str(out), "--quiet"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        # 42 samples in the CSV (and its header): the HDF5 file trails it by at most two (below),
        # so it then holds at least 40. (Waiting for 40, a kill between the 40th sample's CSV
        # and HDF5 writes could leave 39 rows; rows >= 40 failed once in a parallel ctest run,
        # most likely so.)
        while time.monotonic() < deadline:
            if (out / "probes.csv").exists() and sum(1 for _ in open(out / "probes.csv")) > 42:
                break
            time.sleep(0.05)
        process.send_signal(signal.SIGKILL)
    finally:
        process.wait()
    table = csv_table(out / "probes.csv")
    with h5py.File(out / "run.h5", "r") as f:
        assert "summary" not in f.attrs
        lengths = [f[name].shape[0] for name in ("t", "q", "v", "lambda", "probes/tip", "probes/energy")]
        # A kill during a flush may leave some datasets one row longer; the samples are the rows
        # that all hold. Each sample goes to the CSV, then to the HDF5 file: the kill may also
        # fall between the two.
        rows = min(lengths)
        assert max(lengths) <= rows + 1
        assert len(table) - 2 <= rows <= len(table) and rows >= 40
        assert np.array_equal(probe_table(f, rows), table[:rows])
    lazy = ancfdae.Result.from_hdf5(out / "run.h5")
    assert lazy.status is None and lazy.samples == rows
    assert len(lazy.t) == rows and lazy.q.shape[0] == rows and np.array_equal(lazy.probes["tip"], table[:rows, 1:4])


def test_a_resumed_run_continues_the_file(tmp_path):
    # The built-in stepper resumes bit for bit: the continued file equals an uninterrupted run's.
    common = ["--set", "outputs.hdf5=run.h5", "--set", "outputs.checkpoint=state.json", "--set",
              "analysis.t_end=0.2", "--quiet"]
    whole = run_command(["ancfdae", "run", PENDULUM, "--out", str(tmp_path / "whole")] + common)
    assert whole.returncode == 0, whole.stderr
    stopped = run_command(["ancfdae", "run", PENDULUM, "--out", str(tmp_path / "part"), "--max-steps", "117"] + common)
    assert stopped.returncode == 3
    resumed = run_command(["ancfdae", "run", PENDULUM, "--out", str(tmp_path / "part"), "--resume",
                           str(tmp_path / "part" / "state.json")] + common)
    assert resumed.returncode == 0, resumed.stderr
    with h5py.File(tmp_path / "whole" / "run.h5", "r") as a, h5py.File(tmp_path / "part" / "run.h5", "r") as b:
        for name in ("t", "q", "v", "lambda", "probes/tip", "probes/energy"):
            assert np.array_equal(a[name][...], b[name][...]), name
        assert json.loads(b.attrs["summary"])["status"] == "success"

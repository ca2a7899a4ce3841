"""ancfdae.run: every example gives the executable's summary and, bit for bit, its CSV probes;
results pickle; the GIL is released during a solve; a solver failure is a Result."""
import glob
import json
import os
import pickle
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import ancfdae
from conftest import EXAMPLES, run_command

EXAMPLE_FILES = sorted(glob.glob(os.path.join(EXAMPLES, "*.json")))


def csv_table(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: os.path.basename(p)[:-5])
def test_run_equals_the_executable(tmp_path, path):
    cli = run_command(["ancfdae", "run", path, "--out", str(tmp_path / "cli"), "--quiet"])
    assert cli.returncode == 0, cli.stderr
    model = ancfdae.Model.from_json(path)
    result = ancfdae.run(model)
    with open(tmp_path / "cli" / model.to_dict().get("outputs", {}).get("summary", "summary.json")) as f:
        summary = json.load(f)
    assert result.summary == summary
    assert result.status == "success" and result.reason is None
    if not result.probes:
        return
    header, table = csv_table(tmp_path / "cli" / model.to_dict()["outputs"].get("csv", "probes.csv"))
    assert header[0] == ("t" if summary["analysis"] == "dynamic" else "load_factor")
    columns = [c for name in result.probes for c in result.columns[name]]
    assert header[1:] == columns
    ours = np.column_stack([result.t] + [result.probes[name] for name in result.probes])
    # Bit for bit: the CSV holds 17 significant digits, which round-trip a double exactly.
    assert ours.shape == table.shape
    assert np.array_equal(ours, table)


def test_the_state_is_kept_when_asked():
    model = ancfdae.Model.from_json(os.path.join(EXAMPLES, "pendulum.json")).with_overrides({"analysis.t_end": 0.1})
    result = ancfdae.run(model, keep_state=True)
    n = result.summary["dofs"]
    assert result.q.shape == (len(result.t), n) and result.v.shape == (len(result.t), n)
    assert result.lam.shape == (len(result.t), 3)
    # The tip probe is the last node's position: q[:, -12:-9].
    assert np.array_equal(result.q[:, -12:-9], result.probes["tip"])
    assert ancfdae.run(model).q is None


def test_modal_results_hold_the_modes():
    result = ancfdae.run(ancfdae.Model.from_json(os.path.join(EXAMPLES, "modal.json")))
    frequencies = [m["frequency_hz"] for m in result.summary["modes"]]
    assert np.array_equal(result.modes["frequency_hz"], frequencies)
    assert result.modes["kind"] == [m["kind"] for m in result.summary["modes"]]
    assert result.modes["shape"].shape == (len(frequencies), result.summary["dofs"])


def test_statics_simulate_and_modal_replace_the_analysis():
    model = ancfdae.Model.from_json(os.path.join(EXAMPLES, "clamped_beam.json"))
    assert ancfdae.statics(model, load_steps=2).summary["load_steps"] >= 2
    assert ancfdae.modal(model, modes=3).modes["frequency_hz"].shape == (3,)
    pendulum = ancfdae.Model.from_json(os.path.join(EXAMPLES, "pendulum.json"))
    dynamic = ancfdae.simulate(pendulum, t_end=0.05, output_dt=0.01, integrator="hht", dt=1e-3)
    assert dynamic.status == "success" and dynamic.summary["integrator"] == "hht"
    assert np.allclose(dynamic.t, [0, 0.01, 0.02, 0.03, 0.04, 0.05], rtol=0, atol=1e-12)


def test_results_pickle():
    model = ancfdae.Model.from_json(os.path.join(EXAMPLES, "pendulum.json")).with_overrides({"analysis.t_end": 0.1})
    result = ancfdae.run(model, keep_state=True)
    again = pickle.loads(pickle.dumps(result))
    assert again.summary == result.summary and again.status == result.status
    assert np.array_equal(again.q, result.q) and np.array_equal(again.probes["tip"], result.probes["tip"])


def test_a_solver_failure_is_a_result_with_what_was_computed(tmp_path):
    model = ancfdae.Model.from_json(os.path.join(EXAMPLES, "pendulum.json")).with_overrides(
        {"analysis.max_steps": 150})
    result = ancfdae.run(model, out=tmp_path)
    assert result.status == "failed" and result.flag == "MAX_STEPS"
    assert "150" in result.reason
    assert 10 <= len(result.t) < 201
    with open(tmp_path / "summary.json") as f:
        assert json.load(f) == result.summary
    _, table = csv_table(tmp_path / "probes.csv")
    assert np.array_equal(table[:, 0], result.t)


def test_the_gil_is_released_during_a_solve():
    # A long solve in one thread; a Python thread counting meanwhile keeps counting.
    model = ancfdae.Model.from_json(os.path.join(EXAMPLES, "slider_crank.json"))
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)

    counter = threading.Thread(target=count)
    counter.start()
    start = time.monotonic()
    result = ancfdae.run(model)
    elapsed = time.monotonic() - start
    done.set()
    counter.join()
    assert result.status == "success"
    # At 100 ticks per second, a counter blocked by the GIL would tick once or twice.
    assert elapsed > 0.5
    assert len([t for t in ticks if start < t < start + elapsed]) > 0.25 * elapsed / 0.01


def test_ctrl_c_stops_the_run_with_what_it_has(tmp_path):
    # SIGINT during a long solve: the run ends at its next step and returns status interrupted.
    script = tmp_path / "long.py"
    script.write_text(
        "import ancfdae, sys\n"
        "model = ancfdae.Model.from_json(sys.argv[1]).with_overrides({'analysis.t_end': 1000})\n"
        "print('started', flush=True)\n"
        "r = ancfdae.run(model)\n"
        "print(r.status, r.flag, len(r.t), r.t[-1] > 0, flush=True)\n")
    process = subprocess.Popen([sys.executable, str(script), os.path.join(EXAMPLES, "pendulum.json")],
                               stdout=subprocess.PIPE, text=True)
    assert process.stdout.readline() == "started\n"
    time.sleep(1.0)
    process.send_signal(signal.SIGINT)
    out, _ = process.communicate(timeout=60)
    assert process.returncode == 0
    status, flag, samples, advanced = out.split()
    assert (status, flag, advanced) == ("interrupted", "INTERRUPTED", "True") and int(samples) > 10


def test_the_kernel_is_named_and_chosen_by_ancfdae_isa():
    assert ancfdae.kernel().split(" (of ")[0] in ("sse2", "avx2", "avx512", "native")
    script = "import ancfdae, json; print(json.dumps([ancfdae.kernel(), ancfdae.run(ancfdae.Model.from_json(%r)" \
             ".with_overrides({'analysis.t_end': 0.01})).status]))" % os.path.join(EXAMPLES, "pendulum.json")
    baseline = ancfdae.kernel().rsplit(", ", 1)[-1].rstrip(")")  # the last copy: sse2 or native
    env = dict(os.environ, ANCFDAE_ISA=baseline)
    done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == [baseline + " (of " + ancfdae.kernel().split(" (of ")[1], "success"]
    bad = "import ancfdae\ntry:\n    ancfdae.kernel()\nexcept ancfdae.BadInput as e:\n    print(e)"
    done = subprocess.run([sys.executable, "-c", bad], env=dict(os.environ, ANCFDAE_ISA="avx1024"),
                          capture_output=True, text=True)
    assert done.stdout.startswith("ANCFDAE_ISA = avx1024: no such kernel; must be auto or one of "), done

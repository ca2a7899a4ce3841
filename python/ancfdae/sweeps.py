"""Parameter sweeps: one model, many cases of JSON-path overrides, run on dask.distributed.

A case is a pure function of its model, so a case whose worker died can be run again and a
sweep can be resumed. With client=None the sweep starts a LocalCluster on this machine (one
single-threaded worker process per core, spawned, OMP_NUM_THREADS=1, 127.0.0.1 only, no
dashboard); client=distributed.Client("tcp://host:8786") runs it on a cluster; executor= takes
any concurrent.futures executor instead.
"""

import itertools
import json
import logging
import os
import tempfile
import time

from . import BadInput, Model, run

__all__ = ["sweep", "cases", "parse_values"]

ROW_FILE = "row.json"
MODEL_FILE = "model.json"


def cases(parameters, mode="grid"):
    """The list of cases, each a dict {path: value}: every combination ("grid", the first
    parameter varying slowest) or the values taken side by side ("zip", all lists of one length)."""
    if not isinstance(parameters, dict) or not parameters:
        raise BadInput("parameters: expected a dict {JSON path: [values]} with at least one path")
    paths = list(parameters)
    values = []
    for path in paths:
        v = parameters[path]
        if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
            raise BadInput(f"parameters[{path!r}]: expected a list of values, got {v!r}")
        v = list(v)
        if not v:
            raise BadInput(f"parameters[{path!r}]: no values")
        values.append(v)
    if mode == "grid":
        return [dict(zip(paths, combination)) for combination in itertools.product(*values)]
    if mode == "zip":
        lengths = {len(v) for v in values}
        if len(lengths) != 1:
            sizes = ", ".join(f"{p}: {len(v)}" for p, v in zip(paths, values))
            raise BadInput(f"mode = zip: the parameters have different numbers of values ({sizes})")
        return [dict(zip(paths, combination)) for combination in zip(*values)]
    raise BadInput(f"mode = {mode!r}: expected 'grid' or 'zip'")


def parse_values(text):
    """The values of a --param list "1e8,2e8,4e8": split at the commas outside brackets and
    quotes, each JSON (a number, [1,2,3], "text") or else a word."""
    items, depth, quoted, current = [], 0, False, ""
    for c in text:
        if c == '"':
            quoted = not quoted
        elif not quoted and c in "[{":
            depth += 1
        elif not quoted and c in "]}":
            depth -= 1
        if c == "," and depth == 0 and not quoted:
            items.append(current)
            current = ""
        else:
            current += c
    items.append(current)
    values = []
    for item in items:
        if item == "":
            raise BadInput(f"--param values {text!r}: an empty value")
        try:
            values.append(json.loads(item))
        except ValueError:
            values.append(item)
    return values


def _case_name(index, count):
    return f"case_{index:0{max(4, len(str(count - 1)))}d}"


def _scalars(result):
    """The scalar results of a run for its row: the end of the run, the probes' last values by
    column, the frequencies."""
    s = result.summary
    row = {}
    for key in ("final_time", "load_factor"):
        if key in s:
            row[key] = s[key]
    if "stats" in s:
        row["steps"] = s["stats"].get("steps")
        row["newton_iterations"] = s["stats"].get("newton_iterations")
    elif "newton_iterations" in s:
        row["newton_iterations"] = s["newton_iterations"]
    for name, values in s.get("probes", {}).items():
        columns = result.columns.get(name) or [f"{name}_{k}" for k in range(len(values))]
        row.update(zip(columns, values))
    for k, mode in enumerate(s.get("modes", []) or [], start=1):
        row[f"f{k}_hz"] = mode["frequency_hz"]
    return row


def _case_data(text):
    """The model of a case written into its folder: its outputs.hdf5 set to trajectory.h5 unless
    it names one."""
    data = json.loads(text)
    data.setdefault("outputs", {}).setdefault("hdf5", "trajectory.h5")
    return data


def run_case(text, source, index, overrides, case_dir):
    """Runs one case (in a worker): the model text with the overrides, its outputs into case_dir
    (None: no files). Returns its row as plain data. Never raises for the case's own failures."""
    start = time.monotonic()
    row = {"case": index, **overrides}
    try:
        model = Model.__new__(Model)
        model._text, model._source = text, source
        model = model.with_overrides(overrides)
        if case_dir is not None:
            model = Model(_case_data(model._text), source)
            os.makedirs(case_dir, exist_ok=True)
            # The row of an earlier run goes first: a row never stands beside another model.
            if os.path.exists(os.path.join(case_dir, ROW_FILE)):
                os.remove(os.path.join(case_dir, ROW_FILE))
            model.to_json(os.path.join(case_dir, MODEL_FILE))
        result = run(model, threads=1, out=case_dir)
        row.update(status=result.status, reason=result.reason, flag=result.flag)
        row.update(_scalars(result))
    except BadInput as e:
        row.update(status="failed", reason=f"bad input: {e}", flag="BAD_INPUT")
    except Exception as e:  # the machinery of this worker, not the case
        row.update(status="failed", reason=f"{type(e).__name__}: {e}", flag="WORKER_ERROR")
    row["wall_seconds"] = time.monotonic() - start
    row["worker"] = f"{os.uname().nodename}:{os.getpid()}"
    if case_dir is not None:
        _write_json(os.path.join(case_dir, ROW_FILE), row)
    return row


def _write_json(path, data):
    directory = os.path.dirname(path) or "."
    fd, temporary = tempfile.mkstemp(dir=directory, prefix=".", suffix=".tmp")
    try:
        os.fchmod(fd, 0o644)
        with os.fdopen(fd, "w") as f:
            json.dump(data, f, indent=1)
            f.write("\n")
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise


def _done_row(case_dir, model_text):
    """The row of a case already run to success in case_dir with this very model, else None."""
    try:
        with open(os.path.join(case_dir, ROW_FILE)) as f:
            row = json.load(f)
        with open(os.path.join(case_dir, MODEL_FILE)) as f:
            stored = json.load(f)
    except (OSError, ValueError):
        return None
    return row if row.get("status") == "success" and stored == _case_data(model_text) else None


class _Local:
    """A LocalCluster and its client for the length of one sweep."""

    def __init__(self, workers):
        import dask
        from distributed import Client, LocalCluster
        # A worker that dies fails its case at once: the sweep's own retries run it again.
        self._config = dask.config.set({"distributed.scheduler.allowed-failures": 0})
        self._config.__enter__()
        self.cluster = self.client = None
        try:
            self.cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                        processes=True, dashboard_address=None, host="127.0.0.1",
                                        silence_logs=logging.ERROR, env={"OMP_NUM_THREADS": "1"})
            self.client = Client(self.cluster)
        except BaseException:
            self.close()
            raise

    def close(self):
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        self._config.__exit__(None, None, None)


def sweep(model, parameters, *, mode="grid", client=None, executor=None, retries=1, progress=True, out=None,
          workers=None):
    """Runs model once per case of parameters and returns a pandas.DataFrame, one row per case.

    parameters  {JSON path: [values]}, such as {"materials[0].E": [1e8, 2e8, 4e8]}
    mode        "grid": every combination; "zip": the lists side by side
    client      a distributed.Client (a cluster); None: a LocalCluster for this sweep
    executor    any concurrent.futures executor instead of dask
    retries     times a case whose worker died (or whose executor failed) is run again
    progress    a progress bar on stderr (tqdm)
    out         a folder: one subfolder per case (its model.json, summary, CSV and HDF5
                trajectory, row.json) and sweep.csv; a sweep into a folder that holds some
                cases already run to success with the same model runs only the others
    workers     worker processes of the LocalCluster (default: the cores)

    Each row holds the case's index and parameter values, status (success, failed,
    interrupted), reason, flag, wall_seconds [s], the worker, and the scalar results: final_time
    [s] or load_factor, steps, newton_iterations, each probe column's last value, and the
    frequencies f1_hz, f2_hz, ... [Hz]. A case that fails is a row with its status, never a lost
    row. Bad input (a path, a value, the model of a case) raises BadInput before any case runs.
    """
    import pandas as pd
    if not isinstance(model, Model):
        raise TypeError(f"sweep() takes an ancfdae.Model, not {type(model).__name__}")
    if client is not None and executor is not None:
        raise BadInput("sweep: give client or executor, not both")
    if not isinstance(retries, int) or retries < 0:
        raise BadInput(f"retries = {retries!r}: must be an integer >= 0")
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise BadInput(f"workers = {workers!r}: must be an integer >= 1")
    if workers is not None and (client is not None or executor is not None):
        raise BadInput("workers: sets the local cluster's workers; a client or an executor has its own")
    all_cases = cases(parameters, mode)
    # Every case's model is checked here, so that bad input costs no run.
    texts = []
    for k, overrides in enumerate(all_cases):
        try:
            texts.append(model.with_overrides(overrides)._text)
        except BadInput as e:
            raise BadInput(f"case {k} {overrides}: {e}") from None
    names = [_case_name(k, len(all_cases)) for k in range(len(all_cases))]
    case_dirs = [None] * len(all_cases)
    rows = [None] * len(all_cases)
    if out is not None:
        out = os.fspath(out)
        try:
            os.makedirs(out, exist_ok=True)
        except OSError as e:
            raise BadInput(f"out {out}: cannot create the folder ({e.strerror})") from None
        case_dirs = [os.path.join(out, n) for n in names]
        for k, d in enumerate(case_dirs):
            rows[k] = _done_row(d, texts[k])
    pending = [k for k in range(len(all_cases)) if rows[k] is None]

    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(all_cases), initial=len(all_cases) - len(pending), unit="case", desc="ancfdae sweep")
    local = None
    try:
        if pending and client is None and executor is None:
            local = _Local(workers)
            client = local.client

        def submit(k):
            task = (run_case, model._text, model._source, k, all_cases[k], case_dirs[k])
            return executor.submit(*task) if executor is not None else client.submit(*task, pure=False)

        attempts = {k: 0 for k in pending}
        futures = {submit(k): k for k in pending}
        for future in _completed(futures, executor is not None):
            k = futures.pop(future)
            try:
                rows[k] = future.result()
            except Exception as e:  # the worker died, the task was cancelled or the executor failed
                attempts[k] += 1
                if attempts[k] <= retries:
                    try:
                        again = submit(k)
                        futures[again] = k
                        continue
                    except Exception as refused:
                        e = refused
                rows[k] = {"case": k, **all_cases[k], "status": "failed",
                           "reason": f"no result in {attempts[k]} attempt{'s' if attempts[k] != 1 else ''}: "
                                     f"{type(e).__name__}: {e}",
                           "flag": "WORKER_LOST"}
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
        if local is not None:
            local.close()
    table = pd.DataFrame(rows)
    if out is not None:
        temporary = os.path.join(out, ".sweep.csv.tmp")
        table.to_csv(temporary, index=False, float_format="%.17g")  # round trip
        os.replace(temporary, os.path.join(out, "sweep.csv"))
    return table


def _completed(futures, stdlib):
    """The futures of the dict futures as they complete, including those added to it meanwhile
    (retries): a cancelled or failed one too, so that its case is retried or becomes a row."""
    if stdlib:
        from concurrent.futures import FIRST_COMPLETED, wait
        while futures:
            yield from wait(list(futures), return_when=FIRST_COMPLETED).done
        return
    from distributed import as_completed
    seen = set(futures)
    completed = as_completed(list(futures))
    for future in completed:
        yield future
        for added in [f for f in futures if f not in seen]:
            seen.add(added)
            completed.add(added)

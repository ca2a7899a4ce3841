"""ancfdae: flexible multibody dynamics with tapered ANCF beams, from Python.

The JSON model file (docs/model-format.md) is the one description of a model: build it as a dict
or read it from a file, run it once, and get whole numpy arrays back.

    import ancfdae
    model = ancfdae.Model.from_json("examples/pendulum.json")
    result = ancfdae.run(model.with_overrides({"analysis.t_end": 0.5}))
    result.t                # sample times [s]
    result.probes["tip"]    # samples x 3: the tip's position [m]

Units are SI throughout (m, kg, s, N, Pa, rad), as in the model files.
"""

import copy
import json
import os

from . import _ancfdae

__version__ = _ancfdae.__version__

BadInput = _ancfdae.BadInput
BadInput.__doc__ = (
    "Bad input: a model, an override or an output that cannot be used; the message names the JSON path, "
    "the value and its unit, as the ancfdae executable's error line does.")

__all__ = ["BadInput", "Model", "Result", "kernel", "run", "statics", "simulate", "modal", "sweep"]


def kernel():
    """The element kernel's instruction set in this process and those of the build,
    "avx512 (of avx512, avx2, sse2)": the best the CPU runs, or the one the environment variable
    ANCFDAE_ISA names (read once per process). Raises BadInput for a bad ANCFDAE_ISA."""
    return _ancfdae.kernel()


def _dumps(data, what):
    """data as JSON text: numpy values as plain numbers and lists; NaN and infinities are BadInput
    (JSON has none)."""
    def plain(value):
        if hasattr(value, "tolist"):
            return value.tolist()
        raise BadInput(f"{what}: {value!r} ({type(value).__name__}) is not a JSON value")
    try:
        return json.dumps(data, allow_nan=False, default=plain)
    except ValueError as e:
        raise BadInput(f"{what}: a value is not a finite number ({e})") from None


class Model:
    """A model file's description as a dict (docs/model-format.md), checked when it is made.

    Models are plain data: they pickle, and a worker process rebuilds the same model from them.
    """

    def __init__(self, data, source=""):
        """A model from the dict data; source (a path) prefixes its error messages."""
        self._text = _ancfdae.check(_dumps(data, "model"), source)
        self._source = source

    @classmethod
    def from_json(cls, path):
        """The model file at path; raises BadInput naming the path and the JSON path of a bad value."""
        path = os.fspath(path)
        try:
            with open(path, "rb") as f:
                text = f.read().decode("utf-8")
        except OSError as e:
            raise BadInput(f"{path}: cannot open the file for reading ({e.strerror})") from None
        except UnicodeDecodeError as e:
            raise BadInput(f"{path}: invalid JSON: not UTF-8 text ({e.reason} at byte {e.start})") from None
        model = cls.__new__(cls)
        model._text = _ancfdae.check(text, path)
        model._source = path
        return model

    @classmethod
    def from_dict(cls, data):
        """The model of a dict shaped like a model file; raises BadInput naming a bad value's JSON path."""
        return cls(data)

    @property
    def source(self):
        """The file the model was read from ("" for a dict)."""
        return self._source

    def to_dict(self):
        """The description as a new dict (editing it does not change the model)."""
        return json.loads(self._text)

    def to_json(self, path):
        """Writes the description to path as a model file."""
        with open(path, "w") as f:
            json.dump(self.to_dict(), f, indent=2)
            f.write("\n")

    def with_overrides(self, overrides):
        """A new model with values replaced by JSON path, such as
        {"materials[0].E": 2e8, "analysis.t_end": 1.0} (the syntax of `ancfdae run --set`).

        Every key and index on the path must exist but the last key, which may be new (the model
        is then checked, so a misspelt key is named). Raises BadInput naming a bad path.
        """
        model = Model.__new__(Model)
        model._text = _ancfdae.override(self._text, _dumps(dict(overrides), "overrides"), self._source)
        model._source = self._source
        return model

    def with_analysis(self, analysis):
        """A new model whose analysis is replaced by the dict analysis."""
        data = self.to_dict()
        data["analysis"] = dict(analysis)
        model = Model.__new__(Model)
        model._text = _ancfdae.check(_dumps(data, "analysis"), self._source)
        model._source = self._source
        return model

    def __eq__(self, other):
        return isinstance(other, Model) and json.loads(self._text) == json.loads(other._text)

    def __repr__(self):
        data = json.loads(self._text)
        what = data.get("title") or self._source or "model"
        return f"<ancfdae.Model {what!r}: {len(data.get('bodies', []))} bodies, " \
               f"{data.get('analysis', {}).get('type', '?')} analysis>"


class Result:
    """The outcome of one run, as plain data (it pickles).

    status      "success", "failed" or "interrupted"
    reason      why it failed (None on success)
    flag        the solver's flag (IDA_SUCCESS, KIN_MAXITER, OUTPUT_FAILED, ...)
    summary     the summary JSON as a dict (the file outputs.summary of `ancfdae run`)
    t           numpy array of the sample times [s] (statics and modal: the load factor [-])
    probes      dict probe name -> numpy array, samples x columns, in the probe's units
    columns     dict probe name -> the column names of the CSV
    q, v, lam   samples x coordinates [m, -], their rates [m/s, 1/s], and the constraint
                multipliers, when run with keep_state=True (v is None for statics and modal)
    modes       modal analyses: dict with "frequency_hz" (numpy, [Hz]), "kind" (list of words)
                and "shape" (modes x coordinates, mass-normalized); None otherwise
    """

    def __init__(self, summary, t, probes, columns, q=None, v=None, lam=None, modes=None):
        self.summary = summary
        self.t = t
        self.probes = probes
        self.columns = columns
        self.q = q
        self.v = v
        self.lam = lam
        self.modes = modes

    @property
    def status(self):
        return self.summary.get("status")

    @property
    def reason(self):
        return self.summary.get("reason")

    @property
    def flag(self):
        return self.summary.get("flag")

    @property
    def ok(self):
        return self.status == "success"

    @classmethod
    def from_hdf5(cls, path):
        """The result stored in an HDF5 trajectory file (outputs.hdf5, --hdf5), read lazily: each
        array is read from the file when it is first used."""
        from ._hdf5 import LazyResult
        return LazyResult(os.fspath(path))

    def __repr__(self):
        return f"<ancfdae.Result {self.status}: {len(self.t)} samples, probes {list(self.probes)}>"


def _result(raw, keep_state):
    import numpy as np
    summary = json.loads(raw["summary"])
    probes = {name: values for name, _, values in raw["probes"]}
    columns = {name: list(cols) for name, cols, _ in raw["probes"]}
    modes = None
    if raw["modes"]:
        modes = {
            "frequency_hz": np.array([f for _, f, _, _ in raw["modes"]]),
            "kind": [k for _, _, k, _ in raw["modes"]],
            "shape": np.array([s for _, _, _, s in raw["modes"]]),
        }
    if keep_state:
        return Result(summary, raw["t"], probes, columns, raw["q"], raw["v"], raw["lam"], modes)
    return Result(summary, raw["t"], probes, columns, modes=modes)


def run(model, *, threads=0, progress=False, keep_state=False, out=None, max_seconds=None):
    """Runs the model's analysis and returns its Result.

    threads      threads of the element loops, 0 = automatic (OMP_NUM_THREADS or all cores)
    progress     progress lines with the ETA on stderr
    keep_state   also keep q, v and lambda of every sample (memory: samples x coordinates)
    out          a folder to write the model's outputs into (summary, CSV, ParaView, HDF5,
                 checkpoint), as `ancfdae run --out` does; None writes no file
    max_seconds  [s] wall-time limit of the analysis (None: the model's own)

    Bad input raises BadInput with the executable's message; a solver failure is a Result with
    status "failed" and everything computed before it. The GIL is released while the engine
    solves, so other Python threads keep running; runs in one process take turns (use
    processes, as sweeps do, to run several at once). Called from the main thread, Ctrl-C
    stops the run at its next step and run returns it with status "interrupted". The
    executable's warnings (redundant constraints, an unstable equilibrium) are not printed.
    """
    if not isinstance(model, Model):
        raise TypeError(f"run() takes an ancfdae.Model, not {type(model).__name__} (use Model.from_dict)")
    if max_seconds is not None and not float(max_seconds) > 0:
        raise BadInput(f"max_seconds = {max_seconds} s: must be > 0")
    limit = float("nan") if max_seconds is None else float(max_seconds)  # NaN: the model's own
    raw = _ancfdae.run(model._text, model._source, "" if out is None else os.fspath(out), bool(keep_state),
                       int(threads), bool(progress), limit)
    return _result(raw, keep_state)


def statics(model, *, threads=0, keep_state=False, out=None, **analysis):
    """Runs model (as run does) with its analysis replaced by a static one with these settings
    (the keys of a model file's static analysis: load_steps, time, max_iterations, ...)."""
    return run(model.with_analysis({"type": "static", **analysis}), threads=threads, keep_state=keep_state, out=out)


def simulate(model, *, threads=0, keep_state=False, out=None, **analysis):
    """Runs model (as run does) with its analysis replaced by a dynamic one with these settings
    (t_end [s], output_dt [s], integrator, dt [s], rtol, ...)."""
    return run(model.with_analysis({"type": "dynamic", **analysis}), threads=threads, keep_state=keep_state, out=out)


def modal(model, *, threads=0, keep_state=False, out=None, **analysis):
    """Runs model (as run does) with its analysis replaced by a modal one with these settings
    (modes, prestress, ...); the frequencies are in result.modes["frequency_hz"] [Hz]."""
    return run(model.with_analysis({"type": "modal", **analysis}), threads=threads, keep_state=keep_state, out=out)


def sweep(model, parameters, **options):
    """A parameter sweep (see ancfdae.sweeps.sweep)."""
    from .sweeps import sweep as _sweep
    return _sweep(model, parameters, **options)

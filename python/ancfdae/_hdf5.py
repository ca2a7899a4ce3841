"""Results read lazily from HDF5 trajectory files (outputs.hdf5, --hdf5) with h5py."""
import json

from . import Result, _ancfdae


class LazyResult(Result):
    """A Result whose arrays are read from its HDF5 file when first used (h5py, python3-h5py).

    A file whose run was killed has no summary: summary is then {"status": None}, and the
    arrays hold every sample flushed before the kill (a kill during a flush can leave some
    datasets one row longer than others: the samples are the rows that all datasets hold).
    """

    def __init__(self, path):
        import h5py
        from . import BadInput
        self.path = path
        try:
            f = h5py.File(path, "r")
        except OSError as e:
            raise BadInput(f"{path}: cannot open it as an HDF5 file ({e})") from None
        with f:
            if f.attrs.get("format") != _ancfdae.HDF5_FORMAT:
                raise BadInput(f"{path}: not an ancfdae trajectory (no attribute format = '{_ancfdae.HDF5_FORMAT}')")
            summary = f.attrs.get("summary")
            self.model = json.loads(f.attrs["model"])
            order = f["probes"].attrs.get("order", "")
            names = [n for n in order.split(",") if n]
            self.columns = {n: f["probes"][n].attrs["columns"].split(",") for n in names}
            has_v = "v" in f
            datasets = ["t", "q", "lambda"] + (["v"] if has_v else []) + ["probes/" + n for n in names]
            self.samples = min(f[d].shape[0] for d in datasets)
        self.summary = json.loads(summary) if summary is not None else {"status": None}
        self._loaded = {}
        self._names = names
        self._has_v = has_v

    def _read(self, name):
        if name not in self._loaded:
            import h5py
            with h5py.File(self.path, "r") as f:
                self._loaded[name] = f[name][:self.samples]
        return self._loaded[name]

    t = property(lambda self: self._read("t"))
    q = property(lambda self: self._read("q"))
    lam = property(lambda self: self._read("lambda"))
    v = property(lambda self: self._read("v") if self._has_v else None)
    modes = None

    @property
    def probes(self):
        return {n: self._read("probes/" + n) for n in self._names}

    def __reduce__(self):
        return (LazyResult, (self.path,))

"""uwbsim from Python: scenes, synthetic UWB measurements, the NLOS classifier and localization.

A thin layer over uwbsim's C++ library (python/module.cc): every call is the library call the `uwbsim`
command makes, so the same seed gives the same rows and the same model bytes. Tables are dicts of numpy
arrays named and typed as the measurement CSV's columns; bad input raises ValueError with the library's
message. See python/README.md.
"""
import json as _json
import os as _os

# A pip-installed package carries the built-in scenes and robots in data/ (setup.py puts them there); a
# build tree finds them in the source tree instead.
_DATA = _os.path.join(_os.path.dirname(__file__), "data")
if _os.path.isdir(_os.path.join(_DATA, "scenes")) and not _os.environ.get("UWBSIM_DATA_DIR"):
    _os.environ["UWBSIM_DATA_DIR"] = _DATA

from . import _uwbsim  # noqa: E402

__all__ = ["Table", "Scene", "Classifier", "train", "localize", "evaluate", "read_csv", "read_linktrack",
           "read_mcap", "builtin_scenes", "InputError"]

InputError = _uwbsim.InputError  # a ValueError


class Table(dict):
    """A measurement table: column name -> numpy array, as the measurement CSV names and types them.

    `source` names where the rows came from; `metadata` is the run metadata (the `<out>.meta.json` a
    generated run has: tag height, tick schedule, seed...) as a dict, or None for a real log.
    """

    def __init__(self, columns, source=None, metadata_json=None):
        super().__init__(columns)
        self.source = source
        self._metadata_json = metadata_json

    @property
    def metadata(self):
        return None if self._metadata_json is None else _json.loads(self._metadata_json)

    @property
    def rows(self):
        return len(next(iter(self.values()))) if self else 0

    def to_pandas(self):
        """The table as a pandas DataFrame (the columns are not copied where pandas can avoid it)."""
        import pandas
        return pandas.DataFrame(dict(self), copy=False)


def _table(result):
    columns, source, metadata_json = result
    return Table(columns, source, metadata_json)


def builtin_scenes():
    """The names of the built-in scenes (office, lobby, corridor, apartment, bedroom, kitchen, workshop, boiler_room)."""
    return _uwbsim.builtin_scenes()


class Scene:
    """A scene: walls, obstacles, materials, anchor layouts, trajectories and walking people."""

    def __init__(self, data):
        self._data = data

    @classmethod
    def load(cls, name_or_path):
        """A built-in scene by name (see builtin_scenes()) or a scene YAML file."""
        return cls(_uwbsim.load_scene(_os.fspath(name_or_path)))

    name = property(lambda self: self._data.name)
    source = property(lambda self: self._data.source)
    default_layout = property(lambda self: self._data.default_layout)
    default_trajectory = property(lambda self: self._data.default_trajectory)
    layouts = property(lambda self: self._data.layouts, doc="layout name -> [{id, x, y, z}] anchors (W, metres)")
    trajectories = property(lambda self: self._data.trajectories,
                            doc="name -> {waypoints: (N, 2) array, speed_mps, loop}")
    materials = property(lambda self: self._data.materials, doc="name -> channel properties")
    people = property(lambda self: self._data.people, doc="names of the walking people")

    @property
    def anchors(self):
        """The default layout's anchors."""
        return self.layouts[self.default_layout]

    def __repr__(self):
        return f"Scene({self.name!r}, layouts={list(self.layouts)}, trajectories={list(self.trajectories)})"

    def generate(self, trajectory=None, duration_s=0.0, seed=1, set=None, randomize=False, layout=None,
                 rate_hz=50.0, people=-1, escort=False, anchor_error_m=0.0, jobs=0):
        """Runs the simulation, as `uwbsim generate --format csv` does, into a Table.

        The rows equal that CSV read back (values rounded as the CSV writes them). `set` maps channel or
        material keys to values (`--set`); duration_s 0 is one lap of the trajectory; `jobs` is the threads
        casting the rays (0: one per core, as the CLI's --jobs), which the rows do not depend on.
        """
        sets = [(str(k), str(v)) for k, v in (set or {}).items()]
        return _table(_uwbsim.generate(self._data, trajectory, float(duration_s), int(seed), sets, bool(randomize),
                                       layout, float(rate_hz), int(people), bool(escort), float(anchor_error_m),
                                       int(jobs)))


def read_csv(path):
    """A measurement CSV (uwbsim's, eWINE's, Hanyang's) as a Table, with its run metadata if it has one."""
    return _table(_uwbsim.read_csv(_os.fspath(path)))


def read_linktrack(path, anchors=None):
    """A LinkTrack NodeFrame2 stream; anchor positions from its sidecar or the `anchors` YAML file."""
    return _table(_uwbsim.read_linktrack(_os.fspath(path), None if anchors is None else _os.fspath(anchors)))


def read_mcap(path, topic=None, anchors=None):
    """A ROS 2 bag (MCAP) with LinkTrack NodeFrame2 messages, as `uwbsim localize` reads it."""
    return _table(_uwbsim.read_mcap(_os.fspath(path), topic, None if anchors is None else _os.fspath(anchors)))


class Classifier:
    """A trained NLOS classifier (a `uwbsim train` model file)."""

    classes_ = (0, 1)  # 0 NLOS, 1 LOS: predict_proba's columns, as scikit-learn orders them

    def __init__(self, data):
        self._data = data

    @classmethod
    def load(cls, path):
        return cls(_uwbsim.load_model(_os.fspath(path)))

    @classmethod
    def from_bytes(cls, data):
        return cls(_uwbsim.model_from_bytes(bytes(data)))

    feature_names = property(lambda self: self._data.feature_names)
    hidden = property(lambda self: self._data.hidden)
    provenance = property(lambda self: self._data.provenance)

    def to_bytes(self):
        """The model file's bytes, as `uwbsim train` writes them."""
        return self._data.to_bytes()

    def save(self, path):
        self._data.save(_os.fspath(path))

    def to_onnx(self):
        """The model as an ONNX graph's bytes, as `uwbsim export --format onnx` writes it (README, "Running an
        exported model in C++"): input `features` [N, F] in feature_names order, output `p_los` [N, 1]."""
        return self._data.to_onnx()

    def predict_proba(self, data):
        """(N, 2) array of [P(NLOS), P(LOS)] per row.

        `data` is a table (any mapping of column -> array: a Table, a dict, a pandas DataFrame), whose
        features are computed as `uwbsim classify` computes them, or an (N, F) array of the model's raw
        features in feature_names order.
        """
        return self._data.predict_proba(data)

    def __repr__(self):
        return f"Classifier({self.hidden} MLP on {','.join(self.feature_names)})"


def train(tables, features=("rx", "fp", "rssd", "std"), hidden=None, epochs=None, seed=None, batch=None, lr=None,
          threads=None, val_fraction=None, patience=None, balance=None, std_window_s=None, recompute_std=False,
          max_rows=0, labels=None, out=None):
    """Trains a classifier on labelled tables, as `uwbsim train` does on files holding the same rows.

    The model's bytes equal the CLI's for the same rows and options. Options left None take the CLI's
    defaults; `labels` gives one label per table (1 all LOS, 0 all NLOS, -1 its own labels); `out` also
    writes the model file.
    """
    if hasattr(tables, "items"):  # one table (a dict, a Table, a DataFrame), not a list of them
        tables = [tables]
    return Classifier(_uwbsim.train(list(tables), _names(features), hidden, epochs, batch, lr, seed, threads,
                                    val_fraction, patience, balance, std_window_s, bool(recompute_std),
                                    int(max_rows), list(labels or []), None if out is None else _os.fspath(out)))


def _names(value):
    """A list of names from a list or one comma-separated string ("wls" is one method, not three)."""
    return [n for n in value.split(",") if n] if isinstance(value, str) else list(value)


def localize(table, methods=(), model=None, tag_z=None, dims=2, epoch_window_s=0.0):
    """Localizes every epoch of a table, as `uwbsim localize` does: a Table of results (one row per epoch and
    method, the results CSV's columns) whose `summary` holds the paper's table as a dict per method.

    `model` is a Classifier or a model file; without one, the weighted methods need a p_los column. In 2-D the
    tag height is `tag_z`, else the table's run metadata's.
    """
    if model is not None and not isinstance(model, Classifier):
        model = Classifier.load(model)
    meta = getattr(table, "_metadata_json", None)
    out = _uwbsim.localize(table, meta, _names(methods), None if model is None else model._data, tag_z, int(dims),
                           float(epoch_window_s))
    results = Table(out["columns"], getattr(table, "source", None))
    results.summary = out["summary"]
    results.summary_table = out["table"]
    results._estimates = out["estimates"]
    return results


def evaluate(results):
    """The paper's table, method -> {availability, mean_m, median_m, sd_m, rmse_m, p90_m, p95_m,
    improvement_vs_nwls_pct, ...}, for a localize() result or a results CSV (`uwbsim localize --out`)."""
    estimates = getattr(results, "_estimates", None)
    target = estimates if estimates is not None else (_os.fspath(results) if isinstance(results, (str, _os.PathLike))
                                                      else results)
    return _uwbsim.evaluate(target)["summary"]

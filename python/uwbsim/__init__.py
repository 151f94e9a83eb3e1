"""uwbsim from Python: scenes, synthetic UWB measurements, the NLOS classifier and localization.

A thin layer over uwbsim's C++ library (python/module.cc): every call is the library call the `uwbsim`
command makes, so the same seed gives the same rows and the same model bytes. Tables are dicts of numpy
arrays named and typed as the measurement CSV's columns; bad input raises ValueError with the library's
message (a keyword of the wrong type: TypeError), checked as the CLI checks its flags and naming the
keyword. Scenes and classifiers pickle; Classifier is also a scikit-learn estimator. See python/README.md.
"""
import inspect as _inspect
import json as _json
import math as _math
import numbers as _numbers
import os as _os

import numpy as _np

# A pip-installed package carries the built-in scenes and robots in data/ (setup.py puts them there); a
# build tree finds them in the source tree instead.
_DATA = _os.path.join(_os.path.dirname(__file__), "data")
if _os.path.isdir(_os.path.join(_DATA, "scenes")) and not _os.environ.get("UWBSIM_DATA_DIR"):
    _os.environ["UWBSIM_DATA_DIR"] = _DATA

from . import _uwbsim  # noqa: E402

__all__ = ["Table", "Scene", "Classifier", "train", "localize", "evaluate", "read_csv", "read_linktrack",
           "read_mcap", "builtin_scenes", "InputError", "__version__"]

InputError = _uwbsim.InputError  # a ValueError
__version__ = _uwbsim.__version__  # the library's, as `uwbsim --version` prints it (CMake's project version)

# ---- the CLI's flag checks (apps/flags.cc), naming the keyword -----------------------------------------
# A value of the wrong type raises TypeError, a bad value InputError (a ValueError), both with the text the
# CLI prints for the flag ("--rate: expected a number in (0, 10000], got '0'"), the keyword in its place.
# The ranges are the CLI flags' (tests/python compare the two messages on the same values).

_LIMITS = _uwbsim._limits  # the library's named limits the flags use: max_epochs, max_batch, max_jobs, ...
_SEED_MAX = 2**64 - 1


def _number_text(v):
    """86400, 0.01, 1e+12: as the CLI prints a range's ends."""
    return f"{v:.0f}" if v == _math.floor(v) and abs(v) < 1e15 else f"{v:g}"


def _refuse_type(name, value, expected):
    raise TypeError(f"{name}: expected {expected}, got {value!r} (a {type(value).__name__})")


def _integer(name, value, lo, hi, expected=None):
    """`value` as an int in [lo, hi] (an int or a numpy integer; never a bool or a float)."""
    expected = expected or f"an integer in [{lo}, {hi}]"
    if isinstance(value, bool) or not isinstance(value, _numbers.Integral):
        _refuse_type(name, value, expected)
    v = int(value)
    if not lo <= v <= hi:
        raise InputError(f"{name}: expected {expected}, got '{v}'")
    return v


def _seed(name, value):
    """A seed: an int in [0, 2^64 - 1], as the CLI's --seed."""
    return _integer(name, value, 0, _SEED_MAX, f"a decimal integer in [0, {_SEED_MAX}]")


def _number(name, value, lo, hi, open_lower=False):
    """`value` as a finite float in [lo, hi] ((lo, hi] with open_lower); NaN and infinities are refused."""
    expected = f"a number in {'(' if open_lower else '['}{_number_text(lo)}, {_number_text(hi)}]"
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        _refuse_type(name, value, expected)
    v = float(value)
    if not _math.isfinite(v):
        raise InputError(f"{name}: expected a finite number, got '{v}'")
    if not (v > lo if open_lower else v >= lo) or v > hi:
        raise InputError(f"{name}: expected {expected}, got '{value}'")
    return v


def _flag(name, value):
    """A bool (or a numpy bool), as a CLI flag is given or not."""
    if not isinstance(value, (bool, _np.bool_)):
        _refuse_type(name, value, "True or False")
    return bool(value)


def _text(name, value):
    """A str or None (the CLI's default)."""
    if value is not None and not isinstance(value, str):
        _refuse_type(name, value, "a str or None")
    return value


def _optional(check, name, value, *limits):
    """None (the CLI's default), else check(name, value, *limits)."""
    return None if value is None else check(name, value, *limits)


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
        """The run metadata as a dict (a fresh one on each call), or None for a table without any."""
        return None if self._metadata_json is None else _json.loads(self._metadata_json)

    @property
    def rows(self):
        """The number of rows (the length of the first column; 0 for a table without columns)."""
        return len(next(iter(self.values()))) if self else 0

    def to_pandas(self):
        """The table as a pandas DataFrame over the same buffers (no copy), read only.

        A write into the frame raises ValueError ("assignment destination is read-only"), so it can never
        change the Table, or what a later call on the Table gives. `to_pandas().copy()` is a writable frame
        of its own; replacing a whole column (`df["x"] = ...`) is allowed and leaves the Table as it was.
        """
        import pandas
        columns = {}
        for name, values in self.items():
            view = _np.asarray(values).view()
            view.flags.writeable = False
            columns[name] = view
        return pandas.DataFrame(columns, copy=False)


def _table(result):
    columns, source, metadata_json = result
    return Table(columns, source, metadata_json)


def builtin_scenes():
    """The names of the built-in scenes (office, lobby, corridor, apartment, bedroom, kitchen, workshop, boiler_room)."""
    return _uwbsim.builtin_scenes()


class Scene:
    """A scene: walls, obstacles, materials, anchor layouts, trajectories and walking people.

    A Scene pickles as its YAML text (with the name or path it was loaded by), so pickle, copy.deepcopy,
    joblib and multiprocessing give the same scene, and the same rows, wherever it is unpickled.
    """

    def __init__(self, data):
        self._data = data

    @classmethod
    def load(cls, name_or_path):
        """A built-in scene by name (see builtin_scenes()) or a scene YAML file."""
        return cls(_uwbsim.load_scene(_os.fspath(name_or_path)))

    def __getstate__(self):
        return {"given": self._data.given, "source": self._data.source, "yaml": self._data.yaml_text}

    def __setstate__(self, state):
        self._data = _uwbsim.scene_from_text(state["given"], state["source"], state["yaml"])

    name = property(lambda self: self._data.name, doc="the scene's YAML `name`")
    source = property(lambda self: self._data.source, doc="the YAML file the scene was read from")
    default_layout = property(lambda self: self._data.default_layout, doc="the layout generate() uses by default")
    default_trajectory = property(lambda self: self._data.default_trajectory,
                                  doc="the trajectory generate() uses by default")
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
        casting the rays (0: one per core, as the CLI's --jobs), which the rows do not depend on. The
        numbers are checked as the CLI's flags check them (TypeError for a wrong type, ValueError for a
        value out of range, naming the keyword).
        """
        if set is not None and not hasattr(set, "items"):
            _refuse_type("set", set, "a mapping of channel or material key to value")
        sets = [(str(k), str(v)) for k, v in (set or {}).items()]
        return _table(_uwbsim.generate(
            self._data, _text("trajectory", trajectory),
            _number("duration_s", duration_s, 0.0, _LIMITS["max_duration_s"]), _seed("seed", seed), sets,
            _flag("randomize", randomize), _text("layout", layout),
            _number("rate_hz", rate_hz, 0.0, _LIMITS["max_rate_hz"], True), _integer("people", people, -1, 10000),
            _flag("escort", escort), _number("anchor_error_m", anchor_error_m, 0.0, 1000.0),
            _integer("jobs", jobs, 0, _LIMITS["max_jobs"])))


def read_csv(path):
    """A measurement CSV (uwbsim's, eWINE's, Hanyang's) as a Table, with its run metadata if it has one."""
    return _table(_uwbsim.read_csv(_os.fspath(path)))


def read_linktrack(path, anchors=None):
    """A LinkTrack NodeFrame2 stream; anchor positions from its sidecar or the `anchors` YAML file."""
    return _table(_uwbsim.read_linktrack(_os.fspath(path), None if anchors is None else _os.fspath(anchors)))


def read_mcap(path, topic=None, anchors=None):
    """A ROS 2 bag (MCAP) with LinkTrack NodeFrame2 messages, as `uwbsim localize` reads it."""
    return _table(_uwbsim.read_mcap(_os.fspath(path), _text("topic", topic),
                                    None if anchors is None else _os.fspath(anchors)))


def _not_fitted():
    message = ("this Classifier is not fitted yet: call fit(X, y), or make one with uwbsim.train, Classifier.load "
               "or Classifier.from_bytes")
    try:
        from sklearn.exceptions import NotFittedError  # what sklearn's own checks expect, where it is installed
    except ImportError:
        return AttributeError(message)
    return NotFittedError(message)


class Classifier:
    """A trained NLOS classifier (a `uwbsim train` model file), and a scikit-learn estimator that trains one.

    `uwbsim.train`, `Classifier.load` and `Classifier.from_bytes` give a trained one. `Classifier(features=...,
    hidden=..., epochs=..., seed=..., ...)` (train()'s options, None for the CLI's defaults) is an unfitted
    estimator: fit(X, y) trains it on a table, as uwbsim.train does, and get_params/set_params, predict,
    predict_proba and score make it work in a scikit-learn Pipeline, clone and cross_val_score. A Classifier
    pickles as its options and its model file's bytes (copy.deepcopy, joblib and multiprocessing work).
    """

    classes_ = _np.array([0, 1])  # 0 NLOS, 1 LOS: predict_proba's columns, as scikit-learn orders them
    _estimator_type = "classifier"  # scikit-learn's is_classifier (stratified folds in cross_val_score)
    _PARAMS = ("features", "hidden", "epochs", "seed", "batch", "lr", "threads", "val_fraction", "patience",
               "balance", "std_window_s", "recompute_std", "max_rows")

    def __init__(self, features=("rx", "fp", "rssd", "std"), hidden=None, epochs=None, seed=None, batch=None,
                 lr=None, threads=None, val_fraction=None, patience=None, balance=None, std_window_s=None,
                 recompute_std=False, max_rows=0):
        # Stored as given (scikit-learn's clone checks that); checked when fit trains.
        self.features = features
        self.hidden = hidden
        self.epochs = epochs
        self.seed = seed
        self.batch = batch
        self.lr = lr
        self.threads = threads
        self.val_fraction = val_fraction
        self.patience = patience
        self.balance = balance
        self.std_window_s = std_window_s
        self.recompute_std = recompute_std
        self.max_rows = max_rows
        self._data = None

    @classmethod
    def _of(cls, data, **params):
        """A trained model's Classifier: its features and layers as the options, with the other `params`."""
        clf = cls(**{"features": list(data.feature_names), "hidden": data.hidden, **params})
        clf._data = data
        return clf

    @classmethod
    def load(cls, path):
        """A model file (`uwbsim train --out`). Raises ValueError naming the file for one that is not a model."""
        return cls._of(_uwbsim.load_model(_os.fspath(path)))

    @classmethod
    def from_bytes(cls, data):
        """A model from a model file's bytes (to_bytes()). Raises ValueError for bytes that are not a model."""
        return cls._of(_uwbsim.model_from_bytes(bytes(data)))

    def _model(self):
        if self._data is None:
            raise _not_fitted()
        return self._data

    feature_names = property(lambda self: self._model().feature_names,
                             doc="the model's raw features, in the order an (N, F) array gives them")
    provenance = property(lambda self: self._model().provenance,
                          doc="what the model was trained on: data, rows, options, validation accuracy, feature ranges")

    def get_params(self, deep=True):
        """The estimator's options, name -> value, as given (scikit-learn's get_params; `deep` is unused)."""
        return {name: getattr(self, name) for name in self._PARAMS}

    def set_params(self, **params):
        """Sets options by name (scikit-learn's set_params) and returns self; fit() trains with them."""
        for name, value in params.items():
            if name not in self._PARAMS:
                raise ValueError(f"Invalid parameter {name!r} for estimator Classifier. Valid parameters are: "
                                 f"{sorted(self._PARAMS)!r}.")
            setattr(self, name, value)
        return self

    def __getstate__(self):
        return {"params": self.get_params(), "model": None if self._data is None else self.to_bytes()}

    def __setstate__(self, state):
        self.__init__(**state["params"])
        if state["model"] is not None:
            self._data = _uwbsim.model_from_bytes(state["model"])

    def fit(self, X, y=None):
        """Trains the model on the table X, as uwbsim.train([X], **get_params()) does, and returns self.

        X is a table (a pandas DataFrame, as scikit-learn's splitters index it, or any mapping of column ->
        array); y, when given, is its labels (1 LOS, 0 NLOS) in place of X's `los` column.
        """
        if y is not None:
            X = dict(X.items(), los=_plain("y", y))
        self._data = _train_model([X], self.get_params(), [], None)
        return self

    def to_bytes(self):
        """The model file's bytes, as `uwbsim train` writes them."""
        return self._model().to_bytes()

    def save(self, path):
        """Writes the model file (to_bytes()) to `path`, atomically, as `uwbsim train --out` does."""
        self._model().save(_os.fspath(path))

    def to_onnx(self):
        """The model as an ONNX graph's bytes, as `uwbsim export --format onnx` writes it (README, "Running an
        exported model in C++"): input `features` [N, F] in feature_names order, output `p_los` [N, 1]."""
        return self._model().to_onnx()

    def predict_proba(self, data):
        """(N, 2) array of [P(NLOS), P(LOS)] per row.

        `data` is a table (any mapping of column -> array: a Table, a dict, a pandas DataFrame), whose
        features are computed as `uwbsim classify` computes them, or an (N, F) array of the model's raw
        features in feature_names order.
        """
        return self._model().predict_proba(data)

    def predict(self, data):
        """The predicted class per row (int64: 1 LOS where P(LOS) >= 0.5, the library's threshold, else 0)."""
        return (self.predict_proba(data)[:, 1] >= 0.5).astype(_np.int64)

    def score(self, X, y=None):
        """The accuracy of predict(X) against y (or X's `los` column), as scikit-learn's score."""
        if y is None and not (hasattr(X, "items") and "los" in X):
            raise InputError("y: expected the labels (1 = LOS), as X has no 'los' column")
        labels = _np.asarray(_plain("y", X["los"] if y is None else y), dtype=float)
        predicted = self.predict(X)
        if labels.shape != predicted.shape or not _np.all((labels == 0) | (labels == 1)):
            raise InputError(f"y: expected a label 0 or 1 (1 = LOS) for each of the {len(predicted)} rows")
        return float(_np.mean(predicted == labels))

    def __repr__(self):
        if self._data is None:
            defaults = _inspect.signature(Classifier).parameters
            given = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items() if v != defaults[k].default)
            return f"Classifier({given})"
        return f"Classifier({self._data.hidden} MLP on {','.join(self.feature_names)})"


def _plain(name, values):
    """`values` (labels) as an array; a numpy masked array is refused (its mask would be dropped)."""
    _uwbsim.refuse_masked(values, name)  # the TypeError a masked table column gets
    return _np.asarray(values)


def _train_model(tables, options, labels, out):
    """The trained model data of train() and Classifier.fit, the options checked as the CLI's train flags."""
    o = options
    max_epochs = _LIMITS["max_epochs"]
    return _uwbsim.train(
        tables, _names("features", o["features"]), _text("hidden", o["hidden"]),
        _optional(_integer, "epochs", o["epochs"], 1, max_epochs),
        _optional(_integer, "batch", o["batch"], 1, _LIMITS["max_batch"]),
        _optional(_number, "lr", o["lr"], 0.0, 1.0, True), None if o["seed"] is None else _seed("seed", o["seed"]),
        _optional(_integer, "threads", o["threads"], 1, 256),
        _optional(_number, "val_fraction", o["val_fraction"], 0.0, 0.9),
        _optional(_integer, "patience", o["patience"], 0, max_epochs), _text("balance", o["balance"]),
        _optional(_number, "std_window_s", o["std_window_s"], 0.0, 3600.0, True),
        _flag("recompute_std", o["recompute_std"]), _integer("max_rows", o["max_rows"], 0, 1_000_000_000),
        [_integer(f"labels[{i}]", v, -1, 1) for i, v in enumerate(labels)], out)


def train(tables, features=("rx", "fp", "rssd", "std"), hidden=None, epochs=None, seed=None, batch=None, lr=None,
          threads=None, val_fraction=None, patience=None, balance=None, std_window_s=None, recompute_std=False,
          max_rows=0, labels=None, out=None):
    """Trains a classifier on labelled tables, as `uwbsim train` does on files holding the same rows.

    The model's bytes equal the CLI's for the same rows and options. Options left None take the CLI's
    defaults, and are checked as the CLI's flags check them; `labels` gives one label per table (1 all
    LOS, 0 all NLOS, -1 its own labels); `out` also writes the model file.
    """
    if hasattr(tables, "items"):  # one table (a dict, a Table, a DataFrame), not a list of them
        tables = [tables]
    options = dict(features=features, hidden=hidden, epochs=epochs, seed=seed, batch=batch, lr=lr, threads=threads,
                   val_fraction=val_fraction, patience=patience, balance=balance, std_window_s=std_window_s,
                   recompute_std=recompute_std, max_rows=max_rows)
    data = _train_model(list(tables), options, list(labels or []), None if out is None else _os.fspath(out))
    return Classifier._of(data, **{k: v for k, v in options.items() if k not in ("features", "hidden")})


def _names(name, value):
    """A list of names from a list or one comma-separated string ("wls" is one method, not three)."""
    if isinstance(value, str):
        return [n for n in value.split(",") if n]
    expected = "a list of names or one comma-separated string"
    if not hasattr(value, "__iter__"):
        _refuse_type(name, value, expected)
    names = list(value)
    for n in names:
        if not isinstance(n, str):
            _refuse_type(name, n, expected)
    return names


def localize(table, methods=(), model=None, tag_z=None, dims=2, epoch_window_s=0.0, condition_column=False):
    """Localizes every epoch of a table, as `uwbsim localize` does: a Table of results whose `summary` holds
    the paper's table as a dict per method.

    The results are the results CSV's (`uwbsim localize --out`): its columns in its order (t_s, method, x,
    y, z, status, n_anchors, error_m; with `condition_column`, condition_number, as --cond-column) and its
    values as it rounds them, so they equal that CSV read by pandas. `model` is a Classifier or a model
    file; without one, the weighted methods need a p_los column. In 2-D the tag height is `tag_z`, else the
    table's run metadata's. The numbers are checked as the CLI's flags check them.
    """
    if model is not None and not isinstance(model, Classifier):
        if not isinstance(model, (str, _os.PathLike)):
            _refuse_type("model", model, "a Classifier or a model file")
        model = Classifier.load(model)
    meta = getattr(table, "_metadata_json", None)
    out = _uwbsim.localize(table, meta, _names("methods", methods), None if model is None else model._model(),
                           _optional(_number, "tag_z", tag_z, -1000.0, 1000.0), _integer("dims", dims, 2, 3),
                           _number("epoch_window_s", epoch_window_s, 0.0, 3600.0),
                           _flag("condition_column", condition_column))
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

"""The Python module against the CLI on the same inputs: the same rows, the same model bytes, the same
localization results, and bad input raising ValueError with the library's message."""
import copy
import json
import math
import os
import pickle
import re
import subprocess
import sys
import threading
import time

import numpy as np
import pandas as pd
import pytest

import uwbsim

SCENE, SECONDS, SEED = "office", 20, 7


@pytest.fixture(scope="module")
def run(tmp_path_factory, cli):
    """One CLI run and the module's run of the same scene, duration and seed."""
    folder = tmp_path_factory.mktemp("run")
    csv = folder / "run.csv"
    cli("generate", "--scene", SCENE, "--duration", SECONDS, "--seed", SEED, "--set", "sigma_los_m=0.05", "--out", csv)
    table = uwbsim.Scene.load(SCENE).generate(duration_s=SECONDS, seed=SEED, set={"sigma_los_m": 0.05})
    return csv, table


def test_scene_is_plain_python_objects():
    scene = uwbsim.Scene.load("corridor")
    assert scene.name == "corridor"
    assert set(uwbsim.builtin_scenes()) >= {"office", "lobby", "corridor", "apartment", "bedroom", "kitchen", "workshop", "boiler_room"}
    anchors = scene.anchors
    assert len(anchors) >= 3 and {"id", "x", "y", "z"} <= set(anchors[0])
    assert scene.default_trajectory in scene.trajectories
    waypoints = scene.trajectories[scene.default_trajectory]["waypoints"]
    assert waypoints.ndim == 2 and waypoints.shape[1] == 2 and len(waypoints) >= 2
    assert all(m["relative_permittivity"] >= 1.0 for m in scene.materials.values())


def test_generate_equals_the_cli_csv_read_by_pandas(run):
    csv, table = run
    expected = pd.read_csv(csv)
    got = table.to_pandas()
    assert list(got.columns) == list(expected.columns)
    pd.testing.assert_frame_equal(got, expected, check_exact=True)


def test_generate_equals_the_cli_csv_without_power_quantization(cli, tmp_path):
    # rssd_db is the CSV's rounding of rx - fp, which the rounded rx and fp give only on 0.5 dB steps.
    csv = tmp_path / "fine.csv"
    cli("generate", "--scene", "lobby", "--duration", 10, "--seed", 2, "--set", "power_quantum_db=0", "--out", csv)
    table = uwbsim.Scene.load("lobby").generate(duration_s=10, seed=2, set={"power_quantum_db": 0})
    pd.testing.assert_frame_equal(table.to_pandas(), pd.read_csv(csv), check_exact=True)


def test_generate_equals_read_csv_of_the_cli_file(run):
    csv, table = run
    read = uwbsim.read_csv(csv)
    assert list(read) == list(table)
    for name in table:
        assert read[name].dtype == table[name].dtype, name
        if table[name].dtype == object:
            assert list(read[name]) == list(table[name]), name
        else:
            np.testing.assert_array_equal(read[name], table[name], err_msg=name)
    assert read.metadata["seed"] == SEED == table.metadata["seed"]
    assert read.metadata["tag_z_m"] == table.metadata["tag_z_m"]


def test_generate_same_seed_same_rows_other_seed_other_rows():
    scene = uwbsim.Scene.load(SCENE)
    a, b, c = (scene.generate(duration_s=5, seed=s) for s in (3, 3, 4))
    np.testing.assert_array_equal(a["range_m"], b["range_m"])
    assert not np.array_equal(a["range_m"], c["range_m"])


def test_generate_rows_do_not_depend_on_jobs():
    scene = uwbsim.Scene.load("corridor")
    one, two = (scene.generate(duration_s=12, layout="9", seed=2, escort=True, jobs=j).to_pandas() for j in (1, 2))
    assert len(one) > 3000
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    with pytest.raises(ValueError, match=r"jobs: expected an integer in \[0, 64\], got '-1'"):
        scene.generate(duration_s=1, jobs=-1)


def test_arrays_are_the_library_buffers_not_copies(run):
    _, table = run
    for name, values in table.items():
        if values.dtype != object:
            # Owned by the C++ vector moved into the array, not by a numpy copy.
            assert values.base is not None and values.flags["C_CONTIGUOUS"], name
            assert not values.flags["OWNDATA"], name


def test_train_gives_the_cli_model_bytes(run, cli, tmp_path):
    csv, table = run
    model = tmp_path / "cli.uwbmodel"
    cli("train", "--data", csv, "--features", "fp_rel,rx_rel,rssd,std_dt", "--hidden", "2x8", "--epochs", 3,
        "--seed", 5, "--balance", "classes", "--out", model)
    ours = uwbsim.train([table], features=["fp_rel", "rx_rel", "rssd", "std_dt"], hidden="2x8", epochs=3, seed=5,
                        balance="classes")
    assert ours.to_bytes() == model.read_bytes()
    from_file = uwbsim.train([uwbsim.read_csv(csv)], features=["fp_rel", "rx_rel", "rssd", "std_dt"], hidden="2x8",
                             epochs=3, seed=5, balance="classes")
    assert from_file.to_bytes() == model.read_bytes()
    other_seed = uwbsim.train([table], features=["fp_rel", "rx_rel", "rssd", "std_dt"], hidden="2x8", epochs=3,
                              seed=6, balance="classes")
    assert other_seed.to_bytes() != model.read_bytes()


def test_model_file_round_trip(run, tmp_path):
    _, table = run
    clf = uwbsim.train([table], hidden="8", epochs=2, seed=1, out=tmp_path / "m.uwbmodel")
    on_disk = (tmp_path / "m.uwbmodel").read_bytes()
    assert clf.to_bytes() == on_disk
    assert uwbsim.Classifier.from_bytes(on_disk).to_bytes() == on_disk
    clf.save(tmp_path / "again.uwbmodel")
    loaded = uwbsim.Classifier.load(tmp_path / "again.uwbmodel")
    assert loaded.to_bytes() == on_disk
    assert loaded.feature_names == ["rx", "fp", "rssd", "std"]
    assert loaded.provenance["training_rows"] > 0


def test_to_onnx_gives_the_cli_export_bytes(run, cli, tmp_path):
    csv, _ = run
    model = tmp_path / "m.uwbmodel"
    cli("train", "--data", csv, "--hidden", "2x8", "--epochs", 2, "--out", model)
    cli("export", "--model", model, "--format", "onnx", "--out", tmp_path / "m.onnx")
    onnx = uwbsim.Classifier.load(model).to_onnx()
    assert onnx == (tmp_path / "m.onnx").read_bytes()
    assert b"feature_names" in onnx and b"p_los" in onnx


def test_predict_proba_matches_cli_classify(run, cli, tmp_path):
    csv, table = run
    model = tmp_path / "m.uwbmodel"
    cli("train", "--data", csv, "--hidden", "2x8", "--epochs", 3, "--out", model)
    out = tmp_path / "p.csv"
    cli("classify", "--model", model, "--data", csv, "--out", out)
    expected = pd.read_csv(out)["p_los"].to_numpy()
    clf = uwbsim.Classifier.load(model)
    proba = clf.predict_proba(table)
    assert proba.shape == (len(expected), 2)
    np.testing.assert_allclose(proba[:, 1], expected, atol=5e-7)  # classify writes 6 decimals
    np.testing.assert_allclose(proba.sum(axis=1), 1.0)
    # The raw-feature path: rx, fp, rssd, std columns in the model's order.
    x = np.column_stack([table["rx_rssi_dbm"], table["fp_rssi_dbm"], table["rssd_db"], table["range_std_m"]])
    np.testing.assert_allclose(clf.predict_proba(x)[:, 1], proba[:, 1], atol=1e-6)
    np.testing.assert_allclose(clf.predict_proba(table.to_pandas())[:, 1], proba[:, 1], atol=0)


def test_localize_and_evaluate_match_the_cli(run, cli, tmp_path):
    csv, table = run
    model = tmp_path / "m.uwbmodel"
    cli("train", "--data", csv, "--hidden", "2x8", "--epochs", 3, "--out", model)
    summary = tmp_path / "s.json"
    cli("localize", "--data", csv, "--model", model, "--out", tmp_path / "r.csv", "--summary", summary)
    expected = {m["method"]: m for m in json.loads(summary.read_text())["methods"]}
    results = uwbsim.localize(table, model=model)
    assert set(results.summary) == set(expected)
    assert uwbsim.evaluate(tmp_path / "r.csv").keys() == expected.keys()  # a results CSV, as `uwbsim evaluate`
    for method, stats in uwbsim.evaluate(results).items():
        for key in ("epochs", "availability", "mean_m", "median_m", "rmse_m", "p95_m"):
            assert stats[key] == pytest.approx(expected[method][key], rel=1e-9, abs=1e-12), (method, key)
    # The results are the CLI's results CSV: its columns, in its order, its values as it rounds them.
    pd.testing.assert_frame_equal(results.to_pandas(), pd.read_csv(tmp_path / "r.csv"), check_exact=True)
    cli("localize", "--data", csv, "--model", model, "--out", tmp_path / "c.csv", "--cond-column")
    with_condition = uwbsim.localize(table, model=model, condition_column=True).to_pandas()
    pd.testing.assert_frame_equal(with_condition, pd.read_csv(tmp_path / "c.csv"), check_exact=True)


def test_bad_input_raises_value_error_with_the_cli_message(cli, tmp_path):
    bad = tmp_path / "bad.uwbmodel"
    bad.write_bytes(b"UWBMODEL" + b"\0" * 10)
    r = cli("classify", "--model", bad, "--data", "x.csv", "--out", tmp_path / "o.csv", check=False)
    assert r.returncode == 2
    with pytest.raises(ValueError) as e:
        uwbsim.Classifier.load(bad)
    assert str(e.value) in r.stderr.strip()
    assert str(bad) in str(e.value)


@pytest.mark.parametrize("call, message", [
    (lambda: uwbsim.Scene.load("no_such_scene"), "no_such_scene"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1, set={"no_such_key": 1}), "no_such_key"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1, trajectory="nowhere"), "nowhere"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1, people=99), "people"),
    (lambda: uwbsim.read_csv("/no/such/file.csv"), "/no/such/file.csv"),
    (lambda: uwbsim.read_linktrack(__file__), "LinkTrack"),
    (lambda: uwbsim.train([{"range_m": [1.0, 2.0]}], epochs=1), r"tables\[0\]: feature .rx. needs column"),
    (lambda: uwbsim.train([], epochs=1), "expected at least one table"),
    (lambda: uwbsim.train([{"range_m": [1.0]}], hidden="three"), "hidden"),
    (lambda: uwbsim.train([{"range_m": [1.0]}], balance="maybe"), "balance"),
    # The keywords are checked as the CLI's flags are (test_keyword_checks_are_the_cli_flags_checks).
    (lambda: uwbsim.train([{"range_m": [1.0]}], std_window_s=4000), r"std_window_s: expected a number in \(0, 3600\]"),
    (lambda: uwbsim.train([{"range_m": [1.0]}], max_rows=2_000_000_000),
     r"max_rows: expected an integer in \[0, 1000000000\], got '2000000000'"),
    (lambda: uwbsim.localize({"range_m": [1.0]}, tag_z=5000.0), r"tag_z: expected a number in \[-1000, 1000\]"),
    (lambda: uwbsim.localize({"range_m": [1.0]}, tag_z=1.0, epoch_window_s=7200),
     r"epoch_window_s: expected a number in \[0, 3600\], got '7200'"),
    (lambda: uwbsim.localize({"range_m": [1.0]}, methods=["teleport"]), "teleport"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1e7), r"duration_s: expected a number in \[0, 86400\]"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=float("nan")), "duration_s: expected a finite number"),
    # Every channel key has a physical range, checked before the run (the CLI's --set refuses the same).
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1, set={"nlos_bias_scale": 1e308}),
     r"nlos_bias_scale: expected a value in \[0, 100\], got 1e\+308"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1, set={"anchor_offset.300": 0.1}),
     r"anchor id in \[0, 255\]"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1, set={"material.concrete.attenuation_db_per_m": 1e300}),
     r"expected a number in \[0, 10000\]"),
    (lambda: uwbsim.train([{"range_m": [1.0]}], hidden="0"), r"hidden: expected LxN .*got '0'"),
    (lambda: uwbsim.evaluate({"t_s": [0.0]}), "expected what uwbsim.localize returned, or a results CSV"),
    (lambda: uwbsim.evaluate("/no/such/results.csv"), "/no/such/results.csv"),
    (lambda: uwbsim.localize([1.0, 2.0]), "expected a table: a mapping of column name"),
    (lambda: uwbsim.localize({"range_m": [[1.0], [2.0]]}), "column 'range_m': expected a 1-D column"),
    (lambda: uwbsim.localize({"range_m": ["near", "far"]}), "column 'range_m': expected numbers"),
    (lambda: uwbsim.localize({"range_m": [1.0], "condition": [3]}), "column 'condition': expected los, nlos_soft"),
    (lambda: uwbsim.localize({"range_m": [1.0], "anchor_id": [256]}), r"column 'anchor_id': expected an anchor id in \[0, 255\]"),
])
def test_bad_calls_raise_value_error_naming_the_field(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_bad_table_values_name_the_row_and_column(run):
    _, table = run
    clf = uwbsim.train([table], hidden="4", epochs=1)
    broken = dict(table)
    broken["rx_rssi_dbm"] = table["rx_rssi_dbm"].copy()
    broken["rx_rssi_dbm"][4] = math.nan
    with pytest.raises(ValueError, match=r"row 5: column 'rx_rssi_dbm': expected a finite number, got nan"):
        clf.predict_proba(broken)
    broken["rx_rssi_dbm"][4] = 20.0
    with pytest.raises(ValueError, match=r"row 5: column 'rx_rssi_dbm': expected a value in \[-150, 0\] dBm"):
        clf.predict_proba(broken)
    short = dict(table)
    short["fp_rssi_dbm"] = table["fp_rssi_dbm"][:-1]
    with pytest.raises(ValueError, match="column 'fp_rssi_dbm' has"):
        clf.predict_proba(short)
    words = dict(table)
    words["condition"] = np.array(["los"] * (len(table["t_s"]) - 1) + ["sideways"], dtype=object)
    with pytest.raises(ValueError, match="expected los, nlos_soft or nlos_hard, got 'sideways'"):
        clf.predict_proba(words)
    with pytest.raises(ValueError, match="expected 4 columns"):
        clf.predict_proba(np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"expected an \(N, F\) array of numbers"):
        clf.predict_proba(np.array([["a", "b", "c", "d"]]))
    assert clf.predict_proba(np.zeros((0, 4))).shape == (0, 2)


def test_one_dataframe_and_comma_separated_names_are_taken(run):
    _, table = run
    clf = uwbsim.train(table.to_pandas(), features="rx,fp,rssd", hidden="4", epochs=1)
    assert clf.feature_names == ["rx", "fp", "rssd"]
    results = uwbsim.localize(table, methods="nwls", tag_z=0.8)
    assert set(results["method"]) == {"nwls"}


def test_library_warnings_reach_python_warnings(run):
    _, table = run
    clf = uwbsim.train([table], hidden="4", epochs=1)
    with_p_los = dict(table, p_los=np.full(table.rows, 0.5))
    with pytest.warns(UserWarning, match="p_los column is ignored"):
        uwbsim.localize(with_p_los, model=clf, tag_z=0.8)


def test_long_calls_release_the_gil():
    scene = uwbsim.Scene.load("corridor")
    stamps = []
    done = threading.Event()

    def spin():
        while not done.is_set():
            stamps.append(time.monotonic())
            time.sleep(0.001)

    spinner = threading.Thread(target=spin)
    spinner.start()
    try:
        start = time.monotonic()
        scene.generate(duration_s=1200, seed=1, jobs=1)  # ~0.5 s; one thread, so the spinner has a core
        end = time.monotonic()
    finally:
        done.set()
        spinner.join()
    # Holding the GIL, the call would keep the spinner out from the moment it starts until it returns: no
    # stamp could fall in its middle. Released, the spinner stamps all through it.
    assert end - start > 0.1, "the run is too short to tell"
    middle = [t for t in stamps if start + 0.03 < t < end - 0.03]
    assert len(middle) >= 10, f"{len(middle)} stamps while generate ran {end - start:.2f} s"


@pytest.mark.parametrize("fmt, suffix", [("linktrack", ".bin"), ("mcap", ".mcap")])
def test_read_linktrack_and_mcap_give_the_runs_rows(run, cli, tmp_path, fmt, suffix):
    csv, table = run
    path = tmp_path / f"run{suffix}"
    cli("generate", "--scene", SCENE, "--duration", SECONDS, "--seed", SEED, "--set", "sigma_los_m=0.05",
        "--format", fmt, "--out", path)
    read = uwbsim.read_linktrack(path) if fmt == "linktrack" else uwbsim.read_mcap(path)
    assert len(read["range_m"]) == table.rows
    np.testing.assert_array_equal(read["anchor_id"], table["anchor_id"])
    np.testing.assert_allclose(read["range_m"], table["range_m"], atol=5e-4)  # NodeFrame2 ranges: 1 mm
    np.testing.assert_allclose(read["rx_rssi_dbm"], table["rx_rssi_dbm"], atol=0.5)  # 0.5 dB steps
    assert {"anchor_x", "anchor_y", "anchor_z"} <= set(read)  # the sidecar's / the bag's /tf_static anchors
    if fmt == "mcap":
        assert read.metadata["seed"] == SEED
    # The localizer takes what the reader gave, as `uwbsim localize` does.
    assert uwbsim.localize(read, tag_z=table.metadata["tag_z_m"]).summary["nwls"]["epochs"] > 0


def test_read_mcap_of_a_file_that_is_not_a_bag_raises(tmp_path):
    bad = tmp_path / "x.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n" + b"\0" * 20)
    with pytest.raises(ValueError, match="x.mcap"):
        uwbsim.read_mcap(bad)


def test_to_pandas_is_a_read_only_view_and_copy_is_writable(run):
    _, table = run
    df = table.to_pandas()
    before = table["range_m"][0]
    column = df.columns.get_loc("range_m")
    with pytest.raises(ValueError, match="read-only"):
        df.iloc[0, column] = 99.0
    with pytest.raises(ValueError, match="read-only"):
        df.loc[0, "range_m"] = 99.0
    with pytest.raises(ValueError, match="read-only"):
        df["range_m"].to_numpy()[0] = 99.0
    assert table["range_m"][0] == before and table.to_pandas()["range_m"][0] == before
    assert np.shares_memory(df["range_m"].to_numpy(), table["range_m"])  # still no copy
    mine = table.to_pandas().copy()
    mine.loc[0, "range_m"] = 99.0
    assert mine["range_m"][0] == 99.0 and table["range_m"][0] == before
    assert table["range_m"].flags["WRITEABLE"]  # the Table's own arrays are not frozen


def _cli_error(cli, *args):
    r = cli(*args, check=False)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    m = re.fullmatch(r"uwbsim: error: (--[a-z-]+): (.*) \(see `uwbsim --help`\)", line)
    assert m, line
    return m.group(1), m.group(2)


# Each row: a keyword, a bad value, its CLI command and flag given the same value as text.
KEYWORD_CHECKS = [
    ("generate", "seed", -1, "--seed", "-1"),
    ("generate", "seed", 2**64, "--seed", str(2**64)),
    ("generate", "duration_s", float("nan"), "--duration", "nan"),
    ("generate", "duration_s", 86401, "--duration", "86401"),
    ("generate", "rate_hz", 0, "--rate", "0"),
    ("generate", "people", -2, "--people", "-2"),
    ("generate", "anchor_error_m", 1001, "--anchor-error", "1001"),
    ("generate", "jobs", 65, "--jobs", "65"),
    ("train", "seed", -1, "--seed", "-1"),
    ("train", "epochs", 0, "--epochs", "0"),
    ("train", "batch", 0, "--batch", "0"),
    ("train", "lr", 2, "--lr", "2"),
    ("train", "threads", 257, "--threads", "257"),
    ("train", "val_fraction", 0.95, "--val-fraction", "0.95"),
    ("train", "patience", -1, "--patience", "-1"),
    ("train", "std_window_s", 0, "--std-window", "0"),
    ("train", "max_rows", -1, "--max-rows", "-1"),
    ("localize", "tag_z", float("nan"), "--tag-z", "nan"),
    ("localize", "tag_z", 5000, "--tag-z", "5000"),
    ("localize", "dims", 4, "--dims", "4"),
    ("localize", "epoch_window_s", -1, "--epoch-window", "-1"),
]


@pytest.mark.parametrize("command, keyword, value, flag, text", KEYWORD_CHECKS,
                         ids=[f"{c}-{k}={t}" for c, k, _, _, t in KEYWORD_CHECKS])
def test_keyword_checks_are_the_cli_flags_checks(run, cli, tmp_path, command, keyword, value, flag, text):
    csv, table = run
    args = {"generate": ["generate", "--scene", SCENE, "--out", tmp_path / "o.csv"],
            "train": ["train", "--data", csv, "--out", tmp_path / "m.uwbmodel"],
            "localize": ["localize", "--data", csv, "--out", tmp_path / "r.csv"]}[command]
    named, cli_message = _cli_error(cli, *args, flag, text)
    assert named == flag
    call = {"generate": lambda: uwbsim.Scene.load(SCENE).generate(**{"duration_s": 1, keyword: value}),
            "train": lambda: uwbsim.train([table], **{"epochs": 1, keyword: value}),
            "localize": lambda: uwbsim.localize(table, **{keyword: value})}[command]
    with pytest.raises(ValueError) as e:
        call()
    assert isinstance(e.value, uwbsim.InputError)
    assert str(e.value) == f"{keyword}: {cli_message}"  # the CLI's words, the keyword for the flag


@pytest.mark.parametrize("call, message", [
    (lambda s: s.generate(duration_s=1, seed=1.9), r"seed: expected a decimal integer in \[0, 18446744073709551615\], "
                                                   r"got 1.9 \(a float\)"),
    (lambda s: s.generate(duration_s=1, seed=2.0), r"seed: .* got 2.0 \(a float\)"),
    (lambda s: s.generate(duration_s=1, seed=True), r"seed: .* got True \(a bool\)"),
    (lambda s: s.generate(duration_s=1, seed="1"), r"seed: .* got '1' \(a str\)"),
    (lambda s: s.generate(duration_s="10"), r"duration_s: expected a number in \[0, 86400\], got '10' \(a str\)"),
    (lambda s: s.generate(duration_s=1, jobs=1.0), r"jobs: expected an integer in \[0, 64\], got 1.0 \(a float\)"),
    (lambda s: s.generate(duration_s=1, people=None), r"people: expected an integer in \[-1, 10000\], got None"),
    (lambda s: s.generate(duration_s=1, randomize="no"), r"randomize: expected True or False, got 'no' \(a str\)"),
    (lambda s: s.generate(duration_s=1, layout=9), r"layout: expected a str or None, got 9 \(a int\)"),
    (lambda s: uwbsim.train([{"range_m": [1.0]}], epochs=2.5), r"epochs: expected an integer in \[1, 100000\], got 2.5"),
    (lambda s: uwbsim.train([{"range_m": [1.0]}], lr="0.1"), r"lr: expected a number in \(0, 1\], got '0.1'"),
    (lambda s: uwbsim.train([{"range_m": [1.0]}], labels=[0.5]), r"labels\[0\]: expected an integer in \[-1, 1\]"),
    (lambda s: uwbsim.localize({"range_m": [1.0]}, dims=2.0), r"dims: expected an integer in \[2, 3\], got 2.0"),
    (lambda s: uwbsim.localize({"range_m": [1.0]}, tag_z="0.8"), r"tag_z: expected a number in \[-1000, 1000\], got"),
    (lambda s: uwbsim.localize({"range_m": [1.0]}, methods=3), r"methods: expected a list of names or one comma"),
    (lambda s: uwbsim.localize({"range_m": [1.0]}, methods=["nwls", 2]), r"methods: expected a list of names .* got 2"),
    (lambda s: uwbsim.localize({"range_m": [1.0]}, model=7), r"model: expected a Classifier or a model file, got 7"),
    (lambda s: uwbsim.train([{"range_m": [1.0]}], features=None), r"features: expected a list of names"),
    (lambda s: s.generate(duration_s=1, set=[("sigma_los_m", 0.1)]), r"set: expected a mapping of channel or material"),
])
def test_a_keyword_of_the_wrong_type_raises_type_error_with_the_cli_range(call, message):
    with pytest.raises(TypeError, match=message):
        call(uwbsim.Scene.load(SCENE))


def test_numpy_numbers_are_taken_as_python_numbers():
    scene = uwbsim.Scene.load(SCENE)
    a = scene.generate(duration_s=np.float32(2), seed=np.uint64(7), jobs=np.int8(1), escort=np.bool_(False))
    b = scene.generate(duration_s=2, seed=7, jobs=1, escort=False)
    pd.testing.assert_frame_equal(a.to_pandas(), b.to_pandas(), check_exact=True)
    top = scene.generate(duration_s=1, seed=2**64 - 1)  # the largest seed is a seed
    assert top.metadata["seed"] == 2**64 - 1


def test_localize_refuses_a_nan_tag_height_instead_of_using_the_metadata(run):
    _, table = run
    assert table.metadata["tag_z_m"] > 0  # what a NaN used to fall back to
    with pytest.raises(ValueError, match="tag_z: expected a finite number, got 'nan'"):
        uwbsim.localize(table, tag_z=float("nan"))
    with pytest.raises(ValueError, match="tag_z: expected a finite number, got 'inf'"):
        uwbsim.localize(table, tag_z=np.inf)


def test_masked_arrays_are_refused_not_read_without_their_mask(run):
    _, table = run
    clf = uwbsim.train([table], hidden="4", epochs=1)
    masked = dict(table, range_m=np.ma.masked_array(table["range_m"], mask=np.arange(table.rows) % 2 == 0))
    with pytest.raises(TypeError, match="table: column 'range_m': expected plain values, got a numpy masked array"):
        uwbsim.localize(masked)
    with pytest.raises(TypeError, match="column 'range_m': .*masked array"):
        uwbsim.train([masked], epochs=1)
    x = np.ma.masked_invalid(np.column_stack([table["rx_rssi_dbm"], table["fp_rssi_dbm"], table["rssd_db"],
                                              table["range_std_m"]]))
    with pytest.raises(TypeError, match="features: expected plain values, got a numpy masked array"):
        clf.predict_proba(x)
    with pytest.raises(TypeError, match="y: expected plain values, got a numpy masked array"):
        uwbsim.Classifier(hidden="4", epochs=1).fit(table.to_pandas(), np.ma.masked_array(table["los"]))
    # Filled, the rows are plain again (NaN range is refused by row, as the CSV reader refuses it).
    with pytest.raises(ValueError, match="row 1: column 'range_m': expected a finite number"):
        uwbsim.localize(dict(masked, range_m=masked["range_m"].filled(np.nan)), tag_z=0.8)


def test_errors_name_the_keyword_not_the_cli_flag(cli, tmp_path):
    stream = tmp_path / "run.bin"
    cli("generate", "--scene", SCENE, "--duration", 5, "--format", "linktrack", "--out", stream)
    os.remove(f"{stream}.anchors.yaml")  # a real stream carries no anchor positions
    r = cli("localize", "--data", stream, "--tag-z", 0.8, "--out", tmp_path / "r.csv", check=False)
    assert "--anchors FILE.yaml" in r.stderr
    with pytest.raises(ValueError) as e:
        uwbsim.localize(uwbsim.read_linktrack(stream), tag_z=0.8)
    assert "anchors='FILE.yaml' (read_linktrack, read_mcap)" in str(e.value)
    assert "--" not in str(e.value)
    # A warning names the keyword too (the library's field tag_z_m is localize()'s tag_z).
    table = uwbsim.Scene.load(SCENE).generate(duration_s=10, seed=7)
    with pytest.warns(UserWarning, match=r"solve 2-D with the tag height known \(tag_z\)$"):
        uwbsim.localize(dict(table, anchor_z=np.full(table.rows, 2.0)), dims=3, methods="nwls")  # anchors in a plane
    # The library's field file_labels is train()'s labels.
    with pytest.raises(ValueError, match=r"^labels: expected one label per data file"):
        uwbsim.train([{"range_m": [1.0]}], labels=[1, 0], epochs=1)


def _same_rows(a, b):
    pd.testing.assert_frame_equal(a.to_pandas(), b.to_pandas(), check_exact=True)


def test_scene_pickles_as_its_yaml_text(tmp_path):
    scene = uwbsim.Scene.load(SCENE)
    data = pickle.dumps(scene)
    again = pickle.loads(data)
    assert pickle.dumps(again) == data  # byte-identical round trip
    assert again.name == scene.name and again.layouts == scene.layouts and again.source == scene.source
    _same_rows(again.generate(duration_s=3, seed=4), scene.generate(duration_s=3, seed=4))
    _same_rows(copy.deepcopy(scene).generate(duration_s=3, seed=4), scene.generate(duration_s=3, seed=4))
    # A scene file that has changed or gone since: the pickle still holds the scene it was.
    path = tmp_path / "mine.yaml"
    path.write_bytes(open(scene.source, "rb").read())
    mine = uwbsim.Scene.load(path)
    first = mine.generate(duration_s=3, seed=4)
    data = pickle.dumps(mine)
    path.write_text("not: a scene\n")
    _same_rows(mine.generate(duration_s=3, seed=4), first)
    path.unlink()
    back = pickle.loads(data)
    _same_rows(back.generate(duration_s=3, seed=4), first)
    assert back.generate(duration_s=1).metadata["scene_source"] == str(path)


def test_classifier_pickles_as_its_model_bytes(run):
    _, table = run
    clf = uwbsim.train([table], hidden="4", epochs=1, seed=3)
    data = pickle.dumps(clf)
    again = pickle.loads(data)
    assert pickle.dumps(again) == data
    assert again.to_bytes() == clf.to_bytes() and copy.deepcopy(clf).to_bytes() == clf.to_bytes()
    np.testing.assert_array_equal(again.predict_proba(table), clf.predict_proba(table))
    unfitted = pickle.loads(pickle.dumps(uwbsim.Classifier(hidden="4", epochs=2)))
    assert unfitted.get_params()["epochs"] == 2 and unfitted._data is None


def _repo():
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_version_is_the_cli_and_cmake_project_version(cli):
    assert cli("--version").stdout.strip() == f"uwbsim {uwbsim.__version__}"
    cmake = open(os.path.join(_repo(), "CMakeLists.txt")).read()
    assert re.search(r"project\(uwbsim VERSION (\S+)", cmake).group(1) == uwbsim.__version__
    pyproject = open(os.path.join(_repo(), "pyproject.toml")).read()
    assert re.search(r'^version = "([^"]+)"', pyproject, re.M).group(1) == uwbsim.__version__


def test_every_public_function_and_method_has_a_docstring():
    missing = []
    for name in uwbsim.__all__:
        obj = getattr(uwbsim, name)
        if callable(obj) and not (obj.__doc__ or "").strip():
            missing.append(name)
        if isinstance(obj, type) and obj.__module__ == "uwbsim":
            for attr, member in vars(obj).items():
                if attr.startswith("_"):
                    continue
                target = member.__func__ if isinstance(member, (classmethod, staticmethod)) else member
                if (callable(target) or isinstance(target, property)) and not (target.__doc__ or "").strip():
                    missing.append(f"{name}.{attr}")
    assert not missing, missing


def test_classifier_is_a_scikit_learn_estimator(run):
    sklearn = pytest.importorskip("sklearn")
    from sklearn.base import clone, is_classifier
    from sklearn.exceptions import NotFittedError
    from sklearn.model_selection import cross_val_score
    from sklearn.pipeline import Pipeline
    from sklearn.preprocessing import FunctionTransformer
    assert sklearn.__version__
    _, table = run
    df = table.to_pandas()
    est = uwbsim.Classifier(hidden="4", epochs=2, seed=5)
    assert is_classifier(est)
    assert est.get_params()["hidden"] == "4" and est.set_params(epochs=3) is est and est.epochs == 3
    with pytest.raises(ValueError, match="Invalid parameter 'depth'"):
        est.set_params(depth=2)
    with pytest.raises(NotFittedError, match="not fitted yet"):
        est.predict(df)
    fresh = clone(est)
    assert fresh is not est and fresh.get_params() == est.get_params()
    # fit(X, y) trains as uwbsim.train does on the same rows and options, y in place of the los column.
    assert est.fit(df.drop(columns=["los"]), df["los"]) is est
    assert est.to_bytes() == uwbsim.train([table], hidden="4", epochs=3, seed=5).to_bytes()
    proba = est.predict_proba(df)
    np.testing.assert_array_equal(est.predict(df), (proba[:, 1] >= 0.5).astype(np.int64))
    assert est.score(df, df["los"]) == pytest.approx(np.mean(est.predict(df) == df["los"]))
    assert est.score(df) == est.score(df, df["los"])  # y defaults to X's los column
    with pytest.raises(ValueError, match="y: expected a label 0 or 1"):
        est.score(df, np.full(len(df), 0.5))
    with pytest.raises(ValueError, match="y: expected the labels"):
        est.score(np.zeros((3, 4)))
    assert repr(uwbsim.Classifier(hidden="4", epochs=2)) == "Classifier(hidden='4', epochs=2)"
    pipe = Pipeline([("rows", FunctionTransformer(None)), ("clf", clone(est))]).fit(df, df["los"])
    np.testing.assert_array_equal(pipe.predict_proba(df), proba)
    scores = cross_val_score(clone(est), df, df["los"], cv=3)
    assert len(scores) == 3 and all(0.0 <= s <= 1.0 for s in scores)
    # classes_ is an array, as scikit-learn's scorers index it to find the LOS column.
    auc = cross_val_score(clone(est), df, df["los"], cv=2, scoring="roc_auc")
    assert np.all(np.isfinite(auc)) and np.all((auc > 0) & (auc <= 1))
    assert pickle.loads(pickle.dumps(pipe)).predict(df).tolist() == pipe.predict(df).tolist()


# Issue "Reliability and ecosystem fixes", item 7: every reader refuses a device, whose read never ends (the
# readers are the CLI's; the subprocess's timeout only guards against a hang).
@pytest.mark.parametrize("call", [
    "uwbsim.read_csv('/dev/zero')",
    "uwbsim.read_linktrack('/dev/zero')",
    "uwbsim.read_mcap('/dev/zero')",
    "uwbsim.Scene.load('/dev/zero')",
    "uwbsim.Classifier.load('/dev/urandom')",
    "uwbsim.evaluate('/dev/zero')",
])
def test_a_device_given_as_a_file_raises_at_once(call):
    script = ("import uwbsim\ntry:\n    " + call + "\nexcept ValueError as e:\n    print(e)\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "is not a regular file (a device, FIFO or socket), expected a file" in done.stdout, done.stdout

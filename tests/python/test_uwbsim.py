"""The Python module against the CLI on the same inputs: the same rows, the same model bytes, the same
localization results, and bad input raising ValueError with the library's message."""
import json
import math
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
    with pytest.raises(ValueError, match="jobs: expected 0 \\(one per core\\) to 64, got -1"):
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
    cli_rows = pd.read_csv(tmp_path / "r.csv")
    assert len(cli_rows) == len(results["t_s"])
    assert list(cli_rows["method"]) == list(results["method"])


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
    # The CLI flags' ranges are the library's, so the module refuses what the CLI refuses.
    (lambda: uwbsim.train([{"range_m": [1.0]}], std_window_s=4000), r"std_window_s: expected a window in \(0, 3600\] s"),
    (lambda: uwbsim.train([{"range_m": [1.0]}], max_rows=2_000_000_000), r"max_rows: expected a number of rows in \[0, 10\^9\]"),
    (lambda: uwbsim.localize({"range_m": [1.0]}, tag_z=5000.0), r"tag_z_m: expected a height in \[-1000, 1000\] m"),
    (lambda: uwbsim.localize({"range_m": [1.0]}, tag_z=1.0, epoch_window_s=7200),
     r"epoch_window_s: expected a window in \[0, 3600\] s"),
    (lambda: uwbsim.localize({"range_m": [1.0]}, methods=["teleport"]), "teleport"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1e7), r"duration_s: expected a duration in \[0, 86400\]"),
    # Every channel key has a physical range, checked before the run (the CLI's --set refuses the same).
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1, set={"nlos_bias_scale": 1e308}),
     r"nlos_bias_scale: expected a value in \[0, 100\], got 1e\+308"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1, set={"anchor_offset.300": 0.1}),
     r"anchor id in \[0, 255\]"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=1, set={"material.concrete.attenuation_db_per_m": 1e300}),
     r"expected a number in \[0, 10000\]"),
    (lambda: uwbsim.train([{"range_m": [1.0]}], hidden="0"), r"hidden: expected LxN .*got '0'"),
    (lambda: uwbsim.Scene.load("office").generate(duration_s=float("nan")), "duration_s"),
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

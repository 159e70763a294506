"""batch gives what `crash batch` writes for the same rows: every input
column, the results (to the 6 significant digits `crash batch` writes),
warnings and error; bad rows keep their place with their error."""

import sys

import numpy as np
import pandas as pd
import pytest

import crash_revisited as cr
from conftest import EXAMPLES
from rows import BAD_ROWS, damage_only, with_bad_rows


def crash_batch(crash, csv, tmp_path, *args):
    out = tmp_path / "crash-batch-out.csv"
    code, _, err = crash("batch", csv, "-o", out, *args)
    assert code == 0, err
    return pd.read_csv(out, dtype=str, keep_default_na=False)


def assert_same(ours: pd.DataFrame, expected: pd.DataFrame, inputs: pd.DataFrame):
    """Our frame against crash batch's CSV (read as text)."""
    assert list(ours.columns) == list(expected.columns)
    assert len(ours) == len(expected) == len(inputs)
    pd.testing.assert_frame_equal(ours[list(inputs.columns)], inputs)
    results = list(ours.columns[len(inputs.columns):])
    assert results == cr.result_columns("us")
    for c in results:
        col = ours[c]
        if col.dtype == np.float64:
            exp = pd.to_numeric(expected[c].replace("", np.nan)).to_numpy(dtype=np.float64)
            np.testing.assert_allclose(col.to_numpy(), exp, rtol=5e-6, atol=1e-8, equal_nan=True, err_msg=c)
        elif c == "input_line":
            assert col.dtype == np.int64
            assert (col.to_numpy() == expected[c].astype(np.int64).to_numpy()).all()
        else:
            assert list(col) == list(expected[c]), c


def test_the_example_file(crash, tmp_path):
    csv = EXAMPLES / "batch-damage-only.csv"
    df = pd.read_csv(csv)
    ours = cr.batch(df)
    assert_same(ours, crash_batch(crash, csv, tmp_path), df)
    # docs/batch.md's figures.
    assert ours["v1_delta_v_damage_mph"].round(4).tolist() == [18.6579, 25.0728]


@pytest.fixture(scope="module")
def nhtsa_rows(tmp_path_factory):
    """600 rows with some broken ones, as a CSV file and as read by pandas."""
    path = tmp_path_factory.mktemp("rows") / "rows.csv"
    pd.DataFrame(with_bad_rows(damage_only(600, seed=5))).to_csv(path, index=False, float_format="%.10g")
    return path, pd.read_csv(path)


def test_nhtsa_rows_give_the_numbers_of_crash_batch(nhtsa_rows, crash, tmp_path):
    path, df = nhtsa_rows
    ours = cr.batch(df)
    expected = crash_batch(crash, path, tmp_path)
    assert_same(ours, expected, df)
    # Most rows computed, with numbers.
    ok = ours["error"] == ""
    assert ok.sum() == len(df) - len(BAD_ROWS)
    assert ours.loc[ok, "v1_delta_v_damage_mph"].notna().all()


def test_six_digits_are_crash_batchs_numbers_exactly(nhtsa_rows, crash, tmp_path):
    path, df = nhtsa_rows
    ours = cr.batch(df, digits=6)
    expected = crash_batch(crash, path, tmp_path)
    for c in cr.result_columns("us"):
        if ours[c].dtype == np.float64:
            exp = pd.to_numeric(expected[c].replace("", np.nan)).to_numpy(dtype=np.float64)
            np.testing.assert_array_equal(ours[c].to_numpy(), exp, err_msg=c)
    with pytest.raises(ValueError, match="digits"):
        cr.batch(df, digits=0)


def test_crash3_mode_for_blank_rows(nhtsa_rows, crash, tmp_path):
    path, df = nhtsa_rows
    assert_same(cr.batch(df, mode="crash3"), crash_batch(crash, path, tmp_path, "--mode", "crash3"), df)


def test_bad_rows_keep_their_place(nhtsa_rows):
    _, df = nhtsa_rows
    ours = cr.batch(df)
    failed = [i for i, e in enumerate(ours["error"]) if e]
    assert failed == BAD_ROWS
    for i in BAD_ROWS:
        assert ours["error"][i].startswith(f"line {i + 2}: "), ours["error"][i]
        assert np.isnan(ours["v1_delta_v_damage_mph"][i])
        assert ours["case_id"][i] == f"R-{i}"
    assert 'v1_damage_width_in = "-72": must be > 0' in ours["error"][3]
    assert "gap" in ours["error"][8]
    assert "xyzzy plugh 1999" in ours["error"][25]


def test_an_index_is_kept(nhtsa_rows):
    _, df = nhtsa_rows
    df = df.iloc[100:140].copy()
    df.index = [f"k{i}" for i in range(len(df))]
    ours = cr.batch(df)
    assert list(ours.index) == list(df.index)
    whole = cr.batch(nhtsa_rows[1])
    np.testing.assert_array_equal(
        ours["v2_delta_v_damage_mph"].to_numpy(), whole["v2_delta_v_damage_mph"].to_numpy()[100:140]
    )


def test_in_memory_columns_give_the_same_results(nhtsa_rows):
    """numpy arrays made in memory (no CSV anywhere): a dict of them and a
    DataFrame of them agree exactly, and agree with the frame read from the
    CSV to the CSV's 10 digits."""
    table = with_bad_rows(damage_only(600, seed=5))
    from_dict = cr.batch(table)
    from_frame = cr.batch(pd.DataFrame(table))
    pd.testing.assert_frame_equal(from_dict, from_frame)
    from_csv = cr.batch(nhtsa_rows[1])
    for c in cr.result_columns("us"):
        a, b = from_dict[c].to_numpy(), from_csv[c].to_numpy()
        if a.dtype == np.float64:
            np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9, equal_nan=True, err_msg=c)
        elif c != "error":  # the error quotes the value as given
            assert list(a) == list(b), c
    assert [bool(e) for e in from_dict["error"]] == [bool(e) for e in from_csv["error"]]


def test_a_row_gives_what_run_gives_for_its_case():
    """The example's first row written as a case file: run() and batch() agree."""
    row = pd.read_csv(EXAMPLES / "batch-damage-only.csv").iloc[[0]]
    ours = cr.batch(row)
    case = {
        "title": "A-17",
        "vehicle": [
            {
                "name": "Vehicle 1", "weight": 4600, "front_axle": 56, "rear_axle": 74, "yaw_radius": 62,
                "length": 212, "width": 79, "front_overhang": 36, "approach_course": 0,
                "damage": {"face": "front", "width": 62, "crush": [10, 12, 13, 13, 12, 10], "pdof": 0,
                           "stiffness": {"A": 302, "B": 47}},
            },
            {
                "name": "Vehicle 2", "weight": 3100, "front_axle": 42, "rear_axle": 63, "yaw_radius": 50,
                "length": 189, "width": 71, "front_overhang": 38, "approach_course": 0,
                "damage": {"face": "rear", "width": 60, "crush": [14, 15, 16, 16, 15, 14], "pdof": 180,
                           "stiffness": {"class": 4}},
            },
        ],
    }
    r = cr.run(case)
    for v in (0, 1):
        for key in ("delta_v_damage", "crush_energy"):
            got = ours[f"v{v + 1}_{key}_" + ("ft_lb" if key == "crush_energy" else "mph")].iloc[0]
            assert got == pytest.approx(r["vehicles"][v][key], rel=1e-12, abs=1e-12), key


def test_a_header_error_is_a_case_error():
    with pytest.raises(cr.CaseError) as info:
        cr.batch({"v1_wieght_lb": [3000.0], "v1_front_axle_in": [40.0]})
    assert any("v1_wieght_lb" in e["rule"] for e in info.value.errors), info.value.errors
    assert "weight_lb" in str(info.value)
    with pytest.raises(cr.CaseError):
        cr.batch({"v1_width": [70.0]})


def test_bad_arguments():
    with pytest.raises(ValueError, match="lengths"):
        cr.batch({"a": [1, 2], "b": [1]})
    with pytest.raises(ValueError, match="mode"):
        cr.batch({"case_id": ["x"]}, mode="fast")
    with pytest.raises(TypeError):
        cr.batch([1, 2, 3])


def test_empty_table(nhtsa_rows):
    _, df = nhtsa_rows
    ours = cr.batch(df.iloc[:0])
    assert len(ours) == 0 and "error" in ours.columns


def test_threads_do_not_change_results(nhtsa_rows):
    _, df = nhtsa_rows
    a, b = cr.batch(df, threads=1), cr.batch(df, threads=2)
    pd.testing.assert_frame_equal(a, b)


def test_without_pandas_a_dict_of_numpy_arrays(nhtsa_rows, monkeypatch):
    _, df = nhtsa_rows
    table = with_bad_rows(damage_only(600, seed=5))
    with_pandas = cr.batch(table)
    monkeypatch.setitem(sys.modules, "pandas", None)
    out = cr.batch(table)
    assert isinstance(out, dict)
    assert list(out) == list(with_pandas.columns)
    assert all(isinstance(v, np.ndarray) and len(v) == 600 for v in out.values())
    np.testing.assert_array_equal(out["v1_delta_v_damage_mph"], with_pandas["v1_delta_v_damage_mph"].to_numpy())
    assert list(out["error"]) == list(with_pandas["error"])


def test_a_pyarrow_table(nhtsa_rows):
    pa = pytest.importorskip("pyarrow")
    _, df = nhtsa_rows
    ours = cr.batch(pa.Table.from_pandas(df, preserve_index=False))
    pd.testing.assert_frame_equal(ours, cr.batch(df))


def test_every_input_form_gives_the_same_results():
    """numpy float and object arrays, lists, pandas categorical and string
    dtypes, a pyarrow-backed frame: the same rows give the same results."""
    table = with_bad_rows(damage_only(300, seed=9))
    base = cr.batch(table)
    as_lists = {k: list(v) for k, v in table.items()}
    pd.testing.assert_frame_equal(cr.batch(as_lists), base)
    frame = pd.DataFrame(table)
    for c in ("v1_face", "v2_face", "v1_class", "v2_nhtsa_vehicle", "mode"):
        frame[c] = frame[c].astype("category")
    ours = cr.batch(frame)
    for c in cr.result_columns("us"):
        assert list(ours[c].fillna(-1)) == list(base[c].fillna(-1)), c
    frame = pd.DataFrame(table)
    for c in ("v1_face", "v2_face", "v1_nhtsa_vehicle"):
        frame[c] = frame[c].astype("string")
    ours = cr.batch(frame)
    for c in cr.result_columns("us"):
        assert list(ours[c].fillna(-1)) == list(base[c].fillna(-1)), c


def test_results_are_numpy_arrays_of_their_own():
    """Numbers are float64, the line int64, texts str; the arrays are the
    batch's own (writable, not views of a buffer)."""
    table = damage_only(50, seed=3)
    out = cr.batch(table)
    v = out["v1_delta_v_damage_mph"].to_numpy()
    assert v.dtype == np.float64 and np.isfinite(v).all()
    assert out["input_line"].to_numpy().tolist() == list(range(2, 52))
    assert set(out["error"]) == {""}
    assert all(isinstance(w, str) for w in out["warnings"])


def test_columns_not_read_are_carried_whatever_they_hold():
    """A column that is not a batch quantity is not converted: any objects
    pass through, untouched, in their place."""
    table = damage_only(20, seed=4)
    table["notes"] = np.array([{"k": i} for i in range(20)], dtype=object)
    out = cr.batch(table)
    assert [d["k"] for d in out["notes"]] == list(range(20))
    assert (out["error"] == "").all()


def test_numbers_in_text_columns_and_text_in_number_columns():
    """A class given as numbers is its text; a number column given as text
    is read as a file's field is (and refused with the file's words)."""
    table = damage_only(40, seed=6)
    base = cr.batch(table)
    t = dict(table)
    t["v1_class"] = np.array([float(c) if c is not None else np.nan for c in table["v1_class"]])
    pd.testing.assert_frame_equal(cr.batch(t)[cr.result_columns("us")], base[cr.result_columns("us")])
    t = dict(table)
    t["v1_weight_lb"] = np.array([str(int(w)) for w in table["v1_weight_lb"]], dtype=object)
    t["v1_weight_lb"][5] = "12,5"
    ours = cr.batch(t)
    assert 'v1_weight_lb = "12,5": not a number (a decimal comma? write 12.5)' in ours["error"][5]
    ok = [i for i in range(40) if i != 5]
    np.testing.assert_array_equal(
        ours["v1_delta_v_damage_mph"].to_numpy()[ok], base["v1_delta_v_damage_mph"].to_numpy()[ok]
    )

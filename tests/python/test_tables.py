"""The table file from Python: exact round trips through the C++ reader
and writer, and every kind of bad file refused with the file and reason."""

import math
import zlib

import numpy as np
import pytest

from evite import _core
from evite import tables as T


def _line_tables(n_s=5, n_a=3, lam=10, mu=8, **kw):
    sc = np.zeros((n_s, 8), np.float32)
    sc[:, 0] = 1000.0 * np.arange(n_s)
    mc = np.stack([-900.0 + 300.0 * np.arange(n_a), 100.0 * np.arange(n_a) - 400.0], axis=1).astype(np.float32)
    return T.empty_tables(sc, mc, mc - 120.0, mc + 120.0, lam=lam, mu=mu, **kw)


def _trained(seed=3, steps=600):
    t = _line_tables(babble_threshold=4, alpha=0.25, curious_probability=0.9, epsilon_motor=333.0)
    c = _core.Controller(t.sensor_centres, t.motor_centres, t.box_lo, t.box_hi, lam=t.lam, mu=t.mu,
                         babble_threshold=t.babble_threshold, alpha=t.alpha,
                         curious_probability=t.curious_probability, epsilon_motor=t.epsilon_motor, seed=seed)
    rng = np.random.default_rng(seed)
    sensors = np.zeros((steps, 8), np.float32)
    sensors[:, 0] = 1000.0 * rng.integers(0, 5, steps) + 3.0
    c.step_many(sensors)
    return c


def _refix_crc(b: bytearray) -> bytes:
    b[-4:] = (zlib.crc32(bytes(b[:-4])) & 0xFFFFFFFF).to_bytes(4, "little")
    return bytes(b)


def test_python_bytes_round_trip_is_exact():
    data = _core.Controller.from_table_bytes(_trained().to_table_bytes()).to_table_bytes()
    t = T.from_bytes(data)
    assert T.to_bytes(t) == data
    assert T.from_bytes(T.to_bytes(t)).equals(t)


def test_python_to_cpp_to_python_is_exact():
    t = _line_tables(lam=10, mu=8, babble_threshold=3, sample_tries=7, alpha=0.3)
    rng = np.random.default_rng(1)
    t.window_sizes[:] = rng.integers(0, 11, t.window_sizes.shape)
    for i in range(t.n_s):
        for j in range(t.n_a):
            t.window_states[i, j, : t.window_sizes[i, j]] = rng.integers(0, t.n_s, t.window_sizes[i, j])
    t.mu_sizes[:] = rng.integers(0, 9, t.n_s)
    for i in range(t.n_s):
        t.mu_actions[i, : t.mu_sizes[i]] = rng.integers(0, t.n_a, t.mu_sizes[i])
    data = T.to_bytes(t)
    c = _core.Controller.from_table_bytes(data)
    back = c.to_table_bytes()
    assert back == data
    assert T.from_bytes(back).equals(t)
    # the C++ side sees the same windows and computes the entropy of each
    for i in range(t.n_s):
        for j in range(t.n_a):
            w = t.window_states[i, j, : t.window_sizes[i, j]]
            assert list(c.window_states(i, j)) == list(w)
            if len(w):
                p = np.bincount(w) / len(w)
                h = -sum(x * math.log(x) for x in p if x > 0)
                assert c.q(i, j) == pytest.approx(h, abs=2e-6)
                assert c.stay_probability(i, j) == pytest.approx(np.mean(w == i))


@pytest.mark.parametrize("options", [{}, {"sensor_space": "log", "ir_table": "webots6", "babble_test": "sum_below",
                                          "motor_vector": "hold", "babble_threshold": 25}])
@pytest.mark.parametrize("steps", [0, 7, 600, 5000])
def test_python_writer_and_cpp_writer_give_the_same_bytes(options, steps):
    # from empty tables to windows that have wrapped round many times (lam 10, mu 8)
    t = _line_tables(**options)
    c = _core.Controller(t.sensor_centres, t.motor_centres, t.box_lo, t.box_hi, lam=t.lam, mu=t.mu, seed=steps,
                         **options)
    rng = np.random.default_rng(steps)
    sensors = np.zeros((steps, 8), np.float32)
    sensors[:, 0] = 1000.0 * rng.integers(0, 5, steps) + 3.0
    c.step_many(sensors)
    mine = T.from_controller(c)
    assert T.to_bytes(mine) == c.to_table_bytes()
    assert mine.equals(T.from_bytes(c.to_table_bytes()))
    # the cases cover empty windows, part-filled ones and full ones whose ring has wrapped
    if steps == 0:
        assert mine.window_sizes.sum() == 0 and mine.mu_sizes.sum() == 0
    if steps == 5000:
        assert mine.window_sizes.max() == t.lam and mine.mu_sizes.max() == t.mu


def test_file_write_and_read(tmp_path):
    t = T.from_bytes(_trained().to_table_bytes())
    path = tmp_path / "k.evtab"
    T.write_tables(path, t)
    assert T.read_tables(path).equals(t)
    assert path.read_bytes() == T.to_bytes(t)


def _good() -> bytes:
    return _trained().to_table_bytes()


def _set_u32(b: bytearray, off: int, v: int) -> None:
    b[off : off + 4] = int(v).to_bytes(4, "little")


def _set_f32(b: bytearray, off: int, v: float) -> None:
    b[off : off + 4] = np.float32(v).tobytes()


LAY = T._layout(5, 3, 10, 8)

CORRUPTIONS = [
    ("truncated", "table_truncated", lambda b: bytes(b[:-1])),
    ("truncated", "table_truncated", lambda b: bytes(b[:40])),
    ("wrong magic", "table_bad_magic", lambda b: bytes(b"EVITEXBL" + b[8:])),
    ("unknown format version", "table_bad_version", lambda b: (_set_u32(b, 8, 3), bytes(b))[-1]),
    ("version 1 has options set", "table_bad_header", lambda b: (b.__setitem__(71, 1), _refix_crc(b))[-1]),
    ("version 2 with every option at its default", "table_bad_header",
     lambda b: (_set_u32(b, 8, 2), _refix_crc(b))[-1]),
    ("sensor_space code 3", "table_bad_parameter",
     lambda b: (_set_u32(b, 8, 2), b.__setitem__(68, 3), _refix_crc(b))[-1]),
    ("CRC mismatch", "table_bad_crc", lambda b: (b.__setitem__(300, b[300] ^ 1), bytes(b))[-1]),
    ("trailing bytes", "table_size_mismatch", lambda b: bytes(b) + b"\0"),
    ("dimensions", "table_dimension_mismatch", lambda b: (_set_u32(b, 28, 6), bytes(b))[-1]),
    ("non-finite centre", "table_non_finite_centre",
     lambda b: (_set_f32(b, LAY["sensor_centres"] + 12, float("nan")), _refix_crc(b))[-1]),
    ("sampling box", "table_bad_box",
     lambda b: (_set_f32(b, LAY["box_lo"], 1e9), _refix_crc(b))[-1]),
    ("longer than lambda", "table_bad_window",
     lambda b: (_set_u32(b, LAY["window_sizes"], 11), _refix_crc(b))[-1]),
    ("mu-window names an action", "table_bad_mu_window",
     lambda b: (_set_u32(b, LAY["mu_sizes"], 8), b.__setitem__(slice(LAY["mu_actions"], LAY["mu_actions"] + 2), b"\x07\x00"),
                _refix_crc(b))[-1]),
    ("alignment padding", "table_bad_padding",
     lambda b: (b.__setitem__(LAY["mu_actions"] - 1, 1), _refix_crc(b))[-1]),
    ("alpha", "table_bad_parameter", lambda b: (_set_f32(b, 52, 2.0), _refix_crc(b))[-1]),
]


@pytest.mark.parametrize("reason,status,corrupt", CORRUPTIONS, ids=[c[1] + ":" + c[0] for c in CORRUPTIONS])
def test_bad_file_is_refused_with_its_reason(tmp_path, reason, status, corrupt):
    bad = corrupt(bytearray(_good()))
    path = tmp_path / "bad.evtab"
    path.write_bytes(bad)
    with pytest.raises(ValueError) as e:
        T.read_tables(path)
    assert str(path) in str(e.value) and reason in str(e.value)
    with pytest.raises(ValueError, match=status):
        _core.Controller.from_table_bytes(bad)


def test_too_large_for_the_compiled_capacities_refused_by_cpp_only():
    n_s = _core.Controller.MAX_SENSOR_CLUSTERS + 1
    t = _line_tables(n_s=n_s, n_a=3, lam=4, mu=4)
    data = T.to_bytes(t)
    assert T.from_bytes(data).n_s == n_s
    with pytest.raises(ValueError, match="table_too_large"):
        _core.Controller.from_table_bytes(data)


def test_writer_refuses_bad_tables_naming_the_file(tmp_path):
    t = _line_tables()
    t.sensor_centres[2, 3] = np.nan
    with pytest.raises(ValueError, match="bad.evtab: sensor_centres: non-finite"):
        T.write_tables(tmp_path / "bad.evtab", t)
    assert not (tmp_path / "bad.evtab").exists()
    t = _line_tables()
    t.window_sizes[0, 0] = 2
    t.window_states[0, 0, 5] = 1
    with pytest.raises(ValueError, match="non-zero padding"):
        T.to_bytes(t)


def test_missing_file_raises_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        T.read_tables(tmp_path / "none.evtab")


def test_sampling_boxes_bound_members():
    mv = np.array([[0, 0], [10, -5], [100, 100], [120, 90]], np.float32)
    lab = np.array([0, 0, 1, 1])
    mc = np.array([[5, -2], [110, 95], [500, 500]], np.float32)
    lo, hi = T.sampling_boxes(mv, lab, mc)
    assert lo.tolist() == [[0, -5], [100, 90], [500, 500]]
    assert hi.tolist() == [[10, 0], [120, 100], [500, 500]]
    with pytest.raises(ValueError, match="labels: expected shape"):
        T.sampling_boxes(mv, lab[:3], mc)


def test_option_names_are_the_cores():
    assert T.OPTIONS == {k: _core.OPTIONS[k] for k in T.OPTIONS}
    d = _core.defaults()["controller"]
    assert {k: v[0] for k, v in T.OPTIONS.items()} == {k: d[k] for k in T.OPTIONS}


@pytest.mark.parametrize("options", [
    {"sensor_space": "distance"}, {"ir_table": "webots6"}, {"babble_test": "some_untried"},
    {"motor_vector": "hold"}, {"sensor_space": "log", "ir_table": "webots6", "babble_test": "sum_below",
                               "motor_vector": "hold", "babble_threshold": 25},
])
def test_options_round_trip_as_version_2_on_both_sides(options):
    t = _line_tables(**options)
    data = T.to_bytes(t)
    assert int.from_bytes(data[8:12], "little") == 2
    c = _core.Controller.from_table_bytes(data)
    assert all(c.params[k] == v for k, v in options.items())
    assert c.to_table_bytes() == data
    assert T.from_bytes(data).equals(t)
    # the C++ writer gives the same bytes from a configured controller
    kw = {k: v for k, v in options.items()}
    c2 = _core.Controller(t.sensor_centres, t.motor_centres, t.box_lo, t.box_hi, lam=t.lam, mu=t.mu,
                          epsilon_motor=t.epsilon_motor, **kw)
    assert c2.to_table_bytes() == data


def test_default_options_keep_version_1_and_the_checked_in_files():
    assert int.from_bytes(T.to_bytes(_line_tables())[8:12], "little") == 1
    import pathlib

    corpus = pathlib.Path(__file__).resolve().parents[1] / "fuzz" / "corpus"
    for name in ("empty_3x2.evtab", "trained_3x2.evtab", "single_cluster.evtab"):
        data = (corpus / name).read_bytes()
        t = T.from_bytes(data, name)
        assert T.to_bytes(t) == data
        assert t.sensor_space == "raw" and t.motor_vector == "redraw"


def test_sum_below_threshold_is_bounded_by_lambda_times_n_a():
    _line_tables(babble_test="sum_below", babble_threshold=30)  # lambda 10 x n_a 3
    with pytest.raises(ValueError, match=r"babble_threshold 31 not in \[1, 30\]"):
        _line_tables(babble_test="sum_below", babble_threshold=31)
    with pytest.raises(ValueError, match="motor_vector 'keep' not one of redraw, hold"):
        _line_tables(motor_vector="keep")


@pytest.mark.parametrize("options", [{"babble_test": "all_below", "babble_threshold": 4},
                                     {"babble_test": "some_untried"},
                                     {"babble_test": "sum_below", "babble_threshold": 25}])
def test_describe_agrees_with_the_controller(options):
    t = _line_tables(**options)
    c = _core.Controller(t.sensor_centres, t.motor_centres, t.box_lo, t.box_hi, lam=t.lam, mu=t.mu, seed=5, **options)
    rng = np.random.default_rng(5)
    sensors = np.zeros((40, 8), np.float32)
    sensors[:, 0] = 1000.0 * rng.integers(0, 5, 40) + 3.0
    c.step_many(sensors)
    t = T.from_controller(c)
    d = T.describe(t)
    assert d["babbling_states"] == sum(c.babbling(i) for i in range(c.n_sensor_clusters))
    assert 0 < d["babbling_states"] < t.n_s or options["babble_test"] != "all_below"
    # and both against the babbling tests and the entropy computed here from the windows alone
    z = t.window_sizes
    still = {"all_below": (z < t.babble_threshold).all(axis=1), "some_untried": (z == 0).any(axis=1),
             "sum_below": z.sum(axis=1) < t.babble_threshold}[t.babble_test]
    assert d["babbling_states"] == int(still.sum())
    assert d["pairs_nonempty"] == int((c.window_sizes() > 0).sum())
    assert d["transitions"] == 39
    q = np.zeros(z.shape)
    for i, j in zip(*np.nonzero(z)):
        p = np.bincount(t.window_states[i, j, : z[i, j]]) / z[i, j]
        q[i, j] = -sum(x * math.log(x) for x in p if x > 0)
    np.testing.assert_allclose(q, c.q_matrix(), atol=2e-6)
    assert d["q_max"] == pytest.approx(float(q.max()), abs=2e-6)
    assert d["q_median"] == pytest.approx(float(np.median(q[z > 0])), abs=2e-6)


def test_table_show_prints_the_file_and_refuses_bad_ones(tmp_path, capsys):
    import json

    from evite.cli import main

    path = tmp_path / "run.evtab"
    T.write_tables(path, T.from_controller(_trained()))
    assert main(["table", "show", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"{path} ({path.stat().st_size:,} bytes, format version 1" in out
    assert "n_s 5 sensor clusters, n_a 3 action clusters, lam 10, mu 8" in out
    assert main(["table", "show", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(json.dumps(T.describe(T.read_tables(path))))
    assert main(["table", "show", str(path), "--centres"]) == 0
    assert len(capsys.readouterr().out.splitlines()) == 9 + 2 + 5 + 2 + 3
    bad = tmp_path / "bad.evtab"
    bad.write_bytes(path.read_bytes()[:-1])
    for target, reason in ((bad, "truncated"), (tmp_path / "none.evtab", "no such table file"),
                           (tmp_path, "a directory, not a table file")):
        assert main(["table", "show", str(target)]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"evite table: error: {target}: ") and reason in err and "Traceback" not in err

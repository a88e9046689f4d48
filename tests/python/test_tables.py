"""The table file from Python: the Python writer and the C++ writer give the same bytes, the C++ reader reads them, and
an independent oracle of the document (table_oracle) agrees with both; every kind of bad file is refused with the
file and the reason."""

import functools
import math
import re
import zlib

import numpy as np
import pytest

import table_oracle as oracle
from evite import _core
from evite import tables as T


def _line_tables(n_s=5, n_a=3, lam=10, mu=8, **params):
    sc = np.zeros((n_s, 8), np.float32)
    sc[:, 0] = 1000.0 * np.arange(n_s)
    mc = np.stack([-900.0 + 300.0 * np.arange(n_a), 100.0 * np.arange(n_a) - 400.0], axis=1).astype(np.float32)
    return T.empty_tables(sc, mc, mc - 120.0, mc + 120.0, lam=lam, mu=mu, **params)


def _controller(t: T.ControllerTables, seed=0):
    return _core.Controller(t.sensor_centres, t.motor_centres, t.box_lo, t.box_hi, seed=seed, **t.params)


@functools.lru_cache(maxsize=None)
def _trained(seed=3, steps=600):
    """A controller that stepped through a random walk of the line's states (made once: the tests only read it)."""
    c = _controller(_line_tables(babble_threshold=4, alpha=0.25, curious_probability=0.9, eps_motor=333.0), seed)
    rng = np.random.default_rng(seed)
    sensors = np.zeros((steps, 8), np.float32)
    sensors[:, 0] = 1000.0 * rng.integers(0, 5, steps) + 3.0
    c.step_many(sensors)
    return c


@functools.lru_cache(maxsize=None)
def _good_file() -> bytes:
    return _trained().to_table_bytes()


def _refix_crc(b: bytearray) -> bytes:
    b[-4:] = (zlib.crc32(bytes(b[:-4])) & 0xFFFFFFFF).to_bytes(4, "little")
    return bytes(b)


def test_the_python_writer_gives_the_cpp_writers_bytes_and_the_oracle_reads_them():
    c = _trained()
    data = T.to_bytes(T.from_controller(c))
    assert data == c.to_table_bytes()
    assert oracle.decode(data).equals(T.from_controller(c))
    assert oracle.encode(T.from_controller(c)) == data


def test_windows_written_in_python_are_the_cpp_controllers_and_its_entropies_are_theirs():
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
    assert c.to_table_bytes() == data
    assert T.from_controller(c).equals(t) and oracle.decode(data).equals(t)
    for i in range(t.n_s):
        for j in range(t.n_a):
            w = t.window_states[i, j, : t.window_sizes[i, j]]
            assert list(c.window_states(i, j)) == list(w)
            if len(w):
                p = np.bincount(w) / len(w)
                assert c.q(i, j) == pytest.approx(-sum(x * math.log(x) for x in p if x > 0), abs=2e-6)
                assert c.stay_probability(i, j) == pytest.approx(np.mean(w == i))


@pytest.mark.parametrize("options", [{}, {"sensor_space": "log", "ir_table": "webots6", "babble_test": "sum_below",
                                          "motor_vector": "hold", "babble_threshold": 25}])
@pytest.mark.parametrize("steps", [0, 7, 600, 5000])
def test_python_writer_and_cpp_writer_give_the_same_bytes(options, steps):
    # from empty tables to windows that have wrapped round many times (lam 10, mu 8)
    c = _controller(_line_tables(**options), seed=steps)
    rng = np.random.default_rng(steps)
    sensors = np.zeros((steps, 8), np.float32)
    sensors[:, 0] = 1000.0 * rng.integers(0, 5, steps) + 3.0
    c.step_many(sensors)
    mine = T.from_controller(c)
    assert T.to_bytes(mine) == c.to_table_bytes()
    assert mine.equals(oracle.decode(c.to_table_bytes()))
    # the cases cover empty windows, part-filled ones and full ones whose ring has wrapped
    if steps == 0:
        assert mine.window_sizes.sum() == 0 and mine.mu_sizes.sum() == 0
    if steps == 5000:
        assert mine.window_sizes.max() == 10 and mine.mu_sizes.max() == 8


def test_file_write_and_read(tmp_path):
    t = T.from_controller(_trained())
    path = tmp_path / "k.evtab"
    T.write_tables(path, t)
    assert T.read_tables(path).equals(t)
    assert path.read_bytes() == T.to_bytes(t)


def _set_u32(b: bytearray, off: int, v: int) -> None:
    b[off : off + 4] = int(v).to_bytes(4, "little")


def _set_f32(b: bytearray, off: int, v: float) -> None:
    b[off : off + 4] = np.float32(v).tobytes()


LAY = oracle.layout(5, 3, 10, 8)

#: (the oracle's reason, the C++ status and what it names, the corruption)
CORRUPTIONS = [
    ("truncated", "table_truncated", lambda b: bytes(b[:-1])),
    ("truncated", "table_truncated", lambda b: bytes(b[:40])),
    ("wrong magic", "table_bad_magic", lambda b: bytes(b"EVITEXBL" + b[8:])),
    ("unknown format version", "table_bad_version", lambda b: (_set_u32(b, 8, 3), bytes(b))[-1]),
    ("version 1 has options set", "table_bad_header", lambda b: (b.__setitem__(71, 1), _refix_crc(b))[-1]),
    ("version 2 with every option at its default", "table_bad_header",
     lambda b: (_set_u32(b, 8, 2), _refix_crc(b))[-1]),
    ("reserved header bytes", "table_bad_header", lambda b: (b.__setitem__(77, 1), _refix_crc(b))[-1]),
    ("sensor_space code 3", "table_bad_parameter: sensor_space must be one of raw, distance, log, got 3",
     lambda b: (_set_u32(b, 8, 2), b.__setitem__(68, 3), _refix_crc(b))[-1]),
    ("CRC mismatch", "table_bad_crc", lambda b: (b.__setitem__(300, b[300] ^ 1), bytes(b))[-1]),
    ("trailing bytes", "table_size_mismatch", lambda b: bytes(b) + b"\0"),
    ("dimensions", "table_dimension_mismatch", lambda b: (_set_u32(b, 28, 6), bytes(b))[-1]),
    ("non-finite centre", "table_non_finite_centre",
     lambda b: (_set_f32(b, LAY["sensor_centres"] + 12, float("nan")), _refix_crc(b))[-1]),
    ("sampling box", "table_bad_box", lambda b: (_set_f32(b, LAY["box_lo"], 1e9), _refix_crc(b))[-1]),
    ("S(i, j) window longer than its length", "table_bad_window",
     lambda b: (_set_u32(b, LAY["window_sizes"], 11), _refix_crc(b))[-1]),
    ("mu-window names an index out of range", "table_bad_mu_window",
     lambda b: (_set_u32(b, LAY["mu_sizes"], 8), b.__setitem__(slice(LAY["mu_actions"], LAY["mu_actions"] + 2), b"\x07\x00"),
                _refix_crc(b))[-1]),
    ("alignment padding", "table_bad_padding", lambda b: (b.__setitem__(LAY["mu_actions"] - 1, 1), _refix_crc(b))[-1]),
    ("alpha", "table_bad_parameter: alpha must be >= 0 and <= 1, got 2", lambda b: (_set_f32(b, 52, 2.0), _refix_crc(b))[-1]),
    ("babble_threshold 0 not in", "table_bad_parameter: babble_threshold",
     lambda b: (_set_u32(b, 44, 0), _refix_crc(b))[-1]),
]


@pytest.mark.parametrize("reason,status,corrupt", CORRUPTIONS, ids=[c[1].split(":")[0] + ":" + c[0] for c in CORRUPTIONS])
def test_a_bad_file_is_refused_by_the_cpp_reader_naming_the_file_and_by_the_oracle(tmp_path, reason, status, corrupt):
    bad = corrupt(bytearray(_good_file()))
    path = tmp_path / "bad.evtab"
    path.write_bytes(bad)
    with pytest.raises(ValueError) as e:
        T.read_tables(path)
    assert str(e.value).startswith(f"{path}: table: {status}"), str(e.value)
    with pytest.raises(ValueError, match=re.escape(reason)):
        oracle.decode(bad)


def test_a_table_above_the_host_build_is_refused_by_the_cpp_reader_and_the_writer_saying_which_size():
    n_s = _core.Controller.MAX_SENSOR_CLUSTERS + 1
    t = oracle.blank(n_s, 3, 4, 4)
    data = oracle.encode(t)
    assert oracle.decode(data).n_s == n_s  # the format holds it; the host build does not
    needs = f"table_too_large: the table needs n_s = {n_s} > {n_s - 1}, this build's capacity"
    with pytest.raises(ValueError, match=needs):
        _core.Controller.from_table_bytes(data)
    with pytest.raises(ValueError, match="big.evtab: table: " + needs):
        T.to_bytes(t, "big.evtab")


def test_the_writer_refuses_bad_tables_naming_the_file(tmp_path):
    t = _line_tables()
    t.sensor_centres[2, 3] = np.nan
    with pytest.raises(ValueError, match="bad.evtab: table: table_non_finite_centre"):
        T.write_tables(tmp_path / "bad.evtab", t)
    assert not (tmp_path / "bad.evtab").exists()
    t = _line_tables()
    t.window_sizes[0, 0] = 2
    t.window_states[0, 0, 5] = 1
    with pytest.raises(ValueError, match="table_bad_window"):
        T.to_bytes(t)
    t = _line_tables()
    t.window_states = t.window_states[:, :, :4]
    with pytest.raises(ValueError, match=r"window_states: expected shape \(5, 3, 10\), got \(5, 3, 4\)"):
        T.to_bytes(t)


def test_missing_file_and_folder_are_refused(tmp_path):
    with pytest.raises(FileNotFoundError, match="none.evtab: no such table file"):
        T.read_tables(tmp_path / "none.evtab")
    with pytest.raises(ValueError, match="a directory, not a table file"):
        T.read_tables(tmp_path)


def test_sampling_boxes_bound_members():
    mv = np.array([[0, 0], [10, -5], [100, 100], [120, 90]], np.float32)
    lab = np.array([0, 0, 1, 1])
    mc = np.array([[5, -2], [110, 95], [500, 500]], np.float32)
    lo, hi = T.sampling_boxes(mv, lab, mc)
    assert lo.tolist() == [[0, -5], [100, 90], [500, 500]]
    assert hi.tolist() == [[10, 0], [120, 100], [500, 500]]
    with pytest.raises(ValueError, match="labels: expected shape"):
        T.sampling_boxes(mv, lab[:3], mc)


def test_the_documents_header_rows_are_the_cpp_field_table():
    # the oracle reads docs/table-format.md's header table: each parameter's byte, type and name, an option's codes
    fields = {d["name"]: d for d in _core.FIELDS["controller"]}
    assert {name: byte for byte, _, name in oracle.PARAMS} == {n: d["header"] for n, d in fields.items()}
    kinds = {"u32": "int", "f32": "float", "u8": "option"}
    assert all(fields[name]["kind"] == kinds[kind] for _, kind, name in oracle.PARAMS)
    assert oracle.OPTIONS == {k: fields[k]["choices"] for k in oracle.OPTIONS}
    assert {k: v[0] for k, v in oracle.OPTIONS.items()} == {k: fields[k]["default"] for k in oracle.OPTIONS}


@pytest.mark.parametrize("options", [
    {"sensor_space": "distance"}, {"ir_table": "webots6"}, {"babble_test": "some_untried"},
    {"motor_vector": "hold"}, {"sensor_space": "log", "ir_table": "webots6", "babble_test": "sum_below",
                               "motor_vector": "hold", "babble_threshold": 25},
])
def test_options_round_trip_as_version_2_on_both_sides(options):
    t = _line_tables(**options)
    data = T.to_bytes(t)
    assert int.from_bytes(data[8:12], "little") == 2 == _core.table_version(**t.params)
    c = _core.Controller.from_table_bytes(data)
    assert all(c.params[k] == v for k, v in options.items())
    assert c.to_table_bytes() == data == oracle.encode(t)
    assert oracle.decode(data).equals(t)


def test_default_options_keep_version_1_and_the_checked_in_files():
    assert int.from_bytes(T.to_bytes(_line_tables())[8:12], "little") == 1
    import pathlib

    corpus = pathlib.Path(__file__).resolve().parents[1] / "fuzz" / "corpus"
    for name in ("empty_3x2.evtab", "trained_3x2.evtab", "single_cluster.evtab"):
        data = (corpus / name).read_bytes()
        t = T.read_tables(corpus / name)
        assert T.to_bytes(t) == data and oracle.decode(data).equals(t)
        assert t.params["sensor_space"] == "raw" and t.params["motor_vector"] == "redraw"


def test_sum_below_threshold_is_bounded_by_lambda_times_n_a():
    _line_tables(babble_test="sum_below", babble_threshold=30)  # lambda 10 x n_a 3
    with pytest.raises(ValueError, match=r"babble_threshold must be >= 0 and <= lam \(babble_test sum_below: <= lam x "
                                         r"n_a\), and >= 1 in a table file, got 31"):
        _line_tables(babble_test="sum_below", babble_threshold=31)
    with pytest.raises(ValueError, match="motor_vector must be one of redraw, hold, got 'keep'"):
        _line_tables(motor_vector="keep")


@pytest.mark.parametrize("options", [{"babble_test": "all_below", "babble_threshold": 4},
                                     {"babble_test": "some_untried"},
                                     {"babble_test": "sum_below", "babble_threshold": 25}])
def test_describe_agrees_with_the_windows(options):
    c = _controller(_line_tables(**options), seed=5)
    rng = np.random.default_rng(5)
    sensors = np.zeros((40, 8), np.float32)
    sensors[:, 0] = 1000.0 * rng.integers(0, 5, 40) + 3.0
    c.step_many(sensors)
    t = T.from_controller(c)
    d = T.describe(c, file_bytes=len(c.to_table_bytes()))
    assert 0 < d["babbling_states"] < t.n_s or options["babble_test"] != "all_below"
    # against the babbling tests and the entropy computed here from the windows alone
    z, thr = t.window_sizes, t.params["babble_threshold"]
    still = {"all_below": (z < thr).all(axis=1), "some_untried": (z == 0).any(axis=1),
             "sum_below": z.sum(axis=1) < thr}[t.params["babble_test"]]
    assert d["babbling_states"] == int(still.sum())
    assert d["pairs_nonempty"] == int((z > 0).sum()) and d["transitions"] == 39
    q = np.zeros(z.shape)
    for i, j in zip(*np.nonzero(z)):
        p = np.bincount(t.window_states[i, j, : z[i, j]]) / z[i, j]
        q[i, j] = -sum(x * math.log(x) for x in p if x > 0)
    assert d["q_max"] == pytest.approx(float(q.max()), abs=2e-6)
    assert d["q_median"] == pytest.approx(float(np.median(q[z > 0])), abs=2e-6)


def test_table_show_prints_the_file_and_refuses_bad_ones(tmp_path, capsys):
    import json

    from evite.cli import main

    path = tmp_path / "run.evtab"
    c = _trained()
    T.write_tables(path, T.from_controller(c))
    assert main(["table", "show", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"{path} ({path.stat().st_size:,} bytes, format version 1" in out
    assert "n_s 5 sensor clusters, n_a 3 action clusters, lam 10, mu 8" in out
    assert "sensor 450, motor 333 (as the discretisation recorded them)" in out
    assert main(["table", "show", str(path), "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown == json.loads(json.dumps(T.describe(c, file_bytes=path.stat().st_size)))
    assert {k: shown[k] for k in c.params if k not in ("lam", "mu")} == {k: v for k, v in c.params.items()
                                                                        if k not in ("lam", "mu")}
    assert main(["table", "show", str(path), "--centres"]) == 0
    assert len(capsys.readouterr().out.splitlines()) == 9 + 2 + 5 + 2 + 3
    bad = tmp_path / "bad.evtab"
    bad.write_bytes(path.read_bytes()[:-1])
    for target, reason in ((bad, "table_truncated"), (tmp_path / "none.evtab", "no such table file"),
                           (tmp_path, "a directory, not a table file")):
        assert main(["table", "show", str(target)]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"evite table: error: {target}: ") and reason in err and "Traceback" not in err

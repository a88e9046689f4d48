"""evite-controller pil refuses what it cannot run before starting QEMU, naming the argument or file.

(The closed loop itself, QEMU against the host simulator byte for byte, is
`make pil-check`, which builds the firmware first.)
"""

import subprocess

import numpy as np

from evite import arenas, tables


def _pil(binary, *args, env=None):
    return subprocess.run([binary, "pil", *args], capture_output=True, text=True, env=env)


def _table(path, n_s=3, lam=20, mu=5):
    rng = np.random.default_rng(0)
    t = tables.empty_tables(rng.uniform(0, 4095, (n_s, 8)).astype(np.float32), np.zeros((2, 2), np.float32),
                            np.full((2, 2), -5, np.float32), np.full((2, 2), 5, np.float32), lam=lam, mu=mu)
    tables.write_tables(path, t)
    return path


def test_missing_arguments_are_named(controller_binary, tmp_path):
    r = _pil(controller_binary, "--arena", "x", "--epochs", "1", "--seed", "0")
    assert r.returncode == 2 and "missing argument --table" in r.stderr
    r = _pil(controller_binary, "--table", "t", "--arena", "x", "--epochs", "1")
    assert r.returncode == 2 and "missing argument --seed" in r.stderr
    r = _pil(controller_binary, "--table", "t", "--arena", "x", "--epochs", "-1", "--seed", "0")
    assert r.returncode == 2 and "--epochs must be an integer >= 0, got '-1'" in r.stderr


def test_update_needs_its_epoch(controller_binary, tmp_path):
    t = _table(tmp_path / "t.evtab")
    r = _pil(controller_binary, "--table", str(t), "--arena", "x", "--epochs", "1", "--seed", "0", "--update", str(t))
    assert r.returncode == 2 and "--update and --update-epoch go together" in r.stderr


def test_a_table_larger_than_the_flash_slot_is_refused(controller_binary, tmp_path):
    # 400 x 2 pairs at lambda 500 (about 800 KB): above the firmware's 384 KB slot
    big = _table(tmp_path / "big.evtab", n_s=400, lam=500, mu=60)
    size = big.stat().st_size
    r = _pil(controller_binary, "--table", str(big), "--arena", "x", "--epochs", "1", "--seed", "0")
    assert r.returncode == 2
    assert f"big.evtab: {size} bytes do not fit the firmware's table slot of 393216" in r.stderr


def test_a_missing_firmware_or_table_is_named(controller_binary, tmp_path):
    t = _table(tmp_path / "t.evtab")
    easy = str(arenas.arena_path("easy"))
    r = _pil(controller_binary, "--table", str(tmp_path / "none.evtab"), "--arena", easy, "--epochs", "1", "--seed", "0")
    assert r.returncode == 2 and "none.evtab: cannot read the table file" in r.stderr
    r = _pil(controller_binary, "--table", str(t), "--arena", easy, "--epochs", "1", "--seed", "0",
             "--firmware", str(tmp_path / "fw.elf"))
    assert r.returncode == 2 and "fw.elf: no such firmware" in r.stderr

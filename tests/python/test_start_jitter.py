"""Start-pose jitter of phase-1 rollouts through evite._core."""

import numpy as np
import pytest

from evite import _core, arenas


def test_jitter_changes_the_start_and_zero_keeps_it():
    a = arenas.load("easy")
    g = np.zeros((2, _core.GENOME_SIZE), np.float32)
    seeds = np.array([4, 4], np.uint64)
    plain = _core.rollout_genomes(a, g, seeds, epochs=3, steps=5)
    zero = _core.rollout_genomes(a, g, seeds, epochs=3, steps=5, start_jitter_m=0.0, start_jitter_rad=0.0)
    assert plain["sensors"].tobytes() == zero["sensors"].tobytes()
    j = _core.rollout_genomes(a, g, seeds, epochs=3, steps=5, start_jitter_m=0.02, start_jitter_rad=1.0)
    assert j["sensors"].tobytes() == _core.rollout_genomes(a, g, seeds, epochs=3, steps=5, start_jitter_m=0.02,
                                                           start_jitter_rad=1.0)["sensors"].tobytes()
    # a still robot reads its start pose: each epoch's starts differ, and differ from the plain start
    first = j["sensors"][0, :, 0]
    assert not np.allclose(first[0], first[1], atol=5) and not np.allclose(first[0], plain["sensors"][0, 0, 0], atol=5)


def test_negative_jitter_is_refused():
    a = arenas.load("easy")
    g = np.zeros((1, _core.GENOME_SIZE), np.float32)
    with pytest.raises(ValueError, match="start_jitter_rad must be >= 0"):
        _core.rollout_genomes(a, g, np.zeros(1, np.uint64), steps=5, start_jitter_rad=-0.1)

"""The GIL is released during long work: another Python thread runs while
a build is under way."""

import threading
import time

import numpy as np

import aag


def test_another_thread_runs_during_a_build():
    rng = np.random.default_rng(3)
    g = 20000
    labels = {f"o{i}": np.repeat(rng.integers(0, 6, size=(40, 3)), g // 40, axis=0) for i in range(10)}
    for x in labels.values():
        flip = rng.random(g) < 0.1
        x[flip, 0] += 1
    done = {}

    def work():
        t0 = time.perf_counter()
        done["result"] = aag.build_arrays(labels, ["h", "v", "c"])
        done["seconds"] = time.perf_counter() - t0

    t = threading.Thread(target=work)
    t.start()
    time.sleep(0.01)  # let the build start (sleep releases the GIL)
    ticks = 0
    while t.is_alive():
        ticks += 1
        time.sleep(0.001)  # main-thread iterations: impossible while the GIL is held
    t.join()
    assert len(done["result"]) == 10
    # 200 000 sites take well over 50 ms even on a fast machine; a held GIL
    # would leave the loop at most one iteration.
    assert done["seconds"] > 0.05
    assert ticks >= 5, (ticks, done["seconds"])

# tests/python/test_analyze.py: Problem.analyze() and its Results: the modes, static load
# cases, shocks and harmonic sweeps as numpy arrays agree with results.json, a selection of
# analyses computes only those, Results survive changes to their Problem, and two threads
# analyse side by side with the same numbers.
import threading

import numpy as np
import pytest

import vibopt


def close(a, b):
    # results.json prints 10 significant digits; the arrays hold the doubles
    return np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float),
                       rtol=1e-9, atol=1e-300, equal_nan=True)


def test_modes_match_json(engine):
    r = engine.analyze()
    j = r.json
    m = r.modes
    assert isinstance(m.frequency_hz, np.ndarray) and m.frequency_hz.shape == (6,)
    assert np.all(np.diff(m.frequency_hz) >= 0)
    assert m.ked.shape == (6, 6) and np.allclose(m.ked.sum(axis=1), 1)
    for i, jm in enumerate(j["modes"]):
        assert close(m.frequency_hz[i], jm["frequency_hz"])
        assert close(m.ked[i], jm["ked"])
        assert close(m.shape[i], jm["shape"])
        assert close(m.decoupling[i], jm["decoupling"])
        assert m.dominant[i] == jm["dominant"]
    assert m.dofs == list(j["dofs"])
    # phi is mass-normalised: phi M phi^T = I with the body's mass and inertia
    M = np.diag([250, 250, 250, 45, 80, 110.0])
    assert np.allclose(m.phi @ M @ m.phi.T, np.eye(6), atol=1e-9)


def test_static_shock_harmonic_match_json(engine):
    r = engine.analyze()
    j = r.json
    s = r.static["weight"]
    js = j["static"][0]
    assert js["load"] == "weight"
    for k, jm in enumerate(js["mounts"]):
        for f in ("deflection", "force", "tangent_stiffness", "travel_used", "moment"):
            assert close(getattr(s, f)[k], jm[f]), f
    assert close(s.translation[0], js["bodies"][0]["translation"])
    # the weight: 250 kg * g carried by the four mounts (local w force, compression)
    assert np.isclose(s.force[:, 2].sum(), 250 * 9.80665, rtol=1e-9)
    h = r.harmonic["unbalance"]
    jh = j["harmonic"][0]
    assert h.frequency_hz.shape == (h.amplitude.shape[0],) and h.amplitude.shape[1] == 6
    assert h.frequency_hz[0] == 0.5 and h.frequency_hz[-1] == 15
    assert close(h.peak_transmissibility, jh["peak_transmissibility"])
    assert close(h.natural_hz, jh["natural_frequencies_hz"])
    for k, jm in enumerate(jh["mounts"]):
        assert close(h.mount_peaks.peak_deflection[k], jm["peak_deflection"])
        assert close(h.mount_peaks.peak_force[k], jm["peak_force"])
    for k, jp in enumerate(jh["peaks"]):
        assert close(h.peak_amplitude[k], jp["amplitude"])
    # the peak deflection of front-left's w axis is the largest of its sweep
    assert close(h.deflection[:, 0, 2].max(), h.mount_peaks.peak_deflection[0, 2])
    sh = r.shock["vertical-shock"]
    jsh = j["shock"][0]
    assert close(sh.t_end, jsh["t_end"])
    for k, jm in enumerate(jsh["mounts"]):
        for f in ("peak_deflection", "time_of_peak", "max_deflection", "min_deflection",
                  "utilisation", "peak_force"):
            assert close(getattr(sh, f)[k], jm[f]), f
    assert close(r.tra.roll_mode_frequency_hz, j["tra"]["roll_mode_frequency_hz"])
    assert r.tra.roll_mode == j["tra"]["roll_mode"]   # 1-based, as a person reads it
    c = r.center_of_stiffness["engine"]
    assert close(c.position, j["center_of_stiffness"][0]["position"])


def test_json_numbers_are_numpy(engine):
    def walk(x, path):
        if isinstance(x, dict):
            for k, v in x.items():
                walk(v, path + "." + k)
        elif isinstance(x, list):
            for i, v in enumerate(x):
                walk(v, "%s[%d]" % (path, i))
        elif isinstance(x, (bool, str)) or x is None:
            pass
        else:
            assert isinstance(x, (np.ndarray, np.floating, np.integer)), (path, type(x))
    walk(engine.analyze().json, "")


def test_selection(engine):
    r = engine.analyze(analyses=("modes", "static"))
    assert r.analyses == ["modes", "static"]
    assert r.modes.frequency_hz.shape == (6,)
    assert "weight" in r.static
    with pytest.raises(AttributeError):
        r.harmonic
    with pytest.raises(AttributeError):
        r.json
    full = engine.analyze()
    assert (full.modes.frequency_hz == r.modes.frequency_hz).all()
    with pytest.raises(ValueError):
        engine.analyze(analyses="everything")


def test_results_survive_changes(engine):
    r1 = engine.analyze()
    f1 = r1.modes.frequency_hz.copy()
    engine.mounts["front-left"].stiffness = [3e5, 3e5, 6e5]
    r2 = engine.analyze()
    assert not np.allclose(f1, r2.modes.frequency_hz)
    # r1 was computed from the problem before the change and still says so, json included
    assert (r1.modes.frequency_hz == f1).all()
    assert list(r1.json["design"]["mounts"][0]["stiffness"]) == [150000, 150000, 300000]
    assert list(r2.json["design"]["mounts"][0]["stiffness"]) == [300000, 300000, 600000]
    del r1
    r3 = engine.analyze()   # a spare analysis reused: the same numbers
    assert (r3.modes.frequency_hz == r2.modes.frequency_hz).all()


def test_two_threads(engine):
    expect = engine.analyze()
    out = [None, None]

    def work(i):
        rs = [engine.analyze() for _ in range(20)]
        out[i] = [(r.modes.frequency_hz, r.harmonic["unbalance"].amplitude) for r in rs]

    ts = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for i in range(2):
        for f, a in out[i]:
            assert (f == expect.modes.frequency_hz).all()
            assert (a == expect.harmonic["unbalance"].amplitude).all()


def test_gil_released(engine):
    """While the main thread optimises (one long library call), another thread runs Python
    code: it ticks in the middle of the call, which it could not with the GIL held."""
    import time
    stop = threading.Event()
    stamps = []

    def count():
        # each stamp is taken holding the GIL (after the sleep gives it up)
        while not stop.is_set():
            time.sleep(0.002)
            stamps.append(time.monotonic())

    t = threading.Thread(target=count)
    t.start()
    try:
        t0 = time.monotonic()
        run = engine.optimize(jobs=1)
        t1 = time.monotonic()
    finally:
        stop.set()
        t.join()
    assert run.feasible
    lo, hi = t0 + 0.3 * (t1 - t0), t1 - 0.3 * (t1 - t0)
    assert any(lo < s < hi for s in stamps), (t0, t1, len(stamps))

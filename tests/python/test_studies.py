# tests/python/test_studies.py: the tolerance Monte Carlo, the sensitivity table and the
# design of experiments from Python, against the vibopt command's results.json.
import json
import subprocess

import numpy as np
import pytest

import vibopt
from conftest import problem_path


def command_json(command, path, tmp_path, *extra):
    out = subprocess.run([command, "--quiet", "--json", *extra, str(path)], check=True,
                         capture_output=True, text=True, cwd=tmp_path).stdout
    return json.loads(out)


def test_sensitivity(engine):
    s = engine.sensitivity()
    assert len(s.params) == 8 and s.params[0] == "front-x"
    assert s.derivative.shape == (len(s.metrics), len(s.params))
    assert s.elasticity.shape == s.derivative.shape
    assert s.analytic.dtype == bool
    r = engine.analyze()
    i = s.metrics.index("mode1.frequency_hz")
    assert np.isclose(s.metric_value[i], r.modes.frequency_hz[0], rtol=1e-12)
    # a finite difference of our own agrees with the table's derivative of mode 1
    k = s.params.index("rear-z")
    h = 1e-6
    z = engine.mounts["rear-left"].position
    def f1(dz):
        # rear-z moves both rear mounts (setting one mount moves only it, except in the
        # module's stand-in for the by-name API, where the design variable drags its
        # partner along: then the second set is not needed)
        q = engine.copy()
        left = q.mounts["rear-left"].position + [0, 0, dz]
        q.mounts["rear-left"].position = left
        right = q.mounts["rear-right"].position
        if right[2] != left[2]:
            q.mounts["rear-right"].position = right + [0, 0, dz]
        return q.analyze(analyses="modes").modes.frequency_hz[0]
    fd = (f1(h) - f1(-h)) / (2 * h)
    assert np.isclose(s.derivative[i, k], fd, rtol=1e-4), (s.derivative[i, k], fd, z)


def test_doe_matches_command(engine, engine_text, command, tmp_path):
    text = engine_text + "\ndoe: {method: lhs, samples: 12, seed: 7}\n"
    path = tmp_path / "e.problem"
    path.write_text(text)
    d = vibopt.loads(text, filename=str(path)).doe(jobs=2)
    assert d.method == "lhs" and d.x.shape == (12, 8) and d.values.shape[0] == 12
    assert d.feasible.dtype == bool and d.nfeasible == int(d.feasible.sum())
    want = command_json(command, path, tmp_path, "--analyze")["doe"]
    # the same design of experiments as the command's results.json doe block
    assert want["points"] == 12 and want["seed"] == 7
    assert want["metrics"] == d.metrics
    assert [v["name"] for v in want["variables"]] == d.variables
    assert np.allclose([v["min"] for v in want["variables"]], d.lo, rtol=1e-9)
    assert want["feasible_points"] == d.nfeasible
    best = want["best"]
    assert d.best is not None and d.x.shape[0] > d.best
    assert np.allclose(best["variables"], d.x[d.best], rtol=1e-9)
    assert np.allclose(best["metrics"], d.values[d.best], rtol=1e-9)
    assert np.isclose(best["objective"], d.objective[d.best], rtol=1e-9)
    # from code: the method, points and seed given (the file has no doe: block)
    s = engine.doe(method="sobol", points=8, seed=3)
    assert s.method == "sobol" and s.x.shape == (8, 8) and s.seed == 3
    assert ((s.x >= s.lo) & (s.x <= s.hi)).all()
    again = vibopt.loads(text + "", filename=str(path)).doe(method="sobol", points=8, seed=3,
                                                            jobs=1)
    assert (again.values == s.values).all()
    with pytest.raises(vibopt.Error):
        engine.doe(method="grid", points=8)
    with pytest.raises(vibopt.Error):
        vibopt.load(problem_path("prism.problem")).doe()   # no design variables


def test_monte_carlo(command, tmp_path):
    path = problem_path("engine-robust.problem")
    p = vibopt.load(path)
    mc = p.monte_carlo(jobs=2)
    assert mc.samples == 8 and mc.seed == 7 and mc.distribution == "normal"
    m = mc.metrics["mode1.frequency_hz"]
    assert m.values.shape == (mc.samples,)
    assert np.isclose(m.mean, m.values.mean(), rtol=1e-12)
    assert m.min == m.values.min() and m.max == m.values.max()
    assert mc.yields and all(0 <= y <= 1 for y in mc.yields.values())
    # the command's robustness section of the design as written: the same statistics
    want = command_json(command, path, tmp_path, "--analyze")["robustness"]
    assert want["samples"] == mc.samples and want["parameters"] == mc.parameters
    for jm in want["metrics"]:
        got = mc.metrics[jm["name"]]
        for k in ("mean", "sd", "min", "max", "p01", "p99"):
            assert np.isclose(getattr(got, k), jm[k], rtol=1e-9), (jm["name"], k)
    # the same bits on one thread; other samples and seed from code
    again = p.monte_carlo(jobs=1)
    assert (again.metrics["mode1.frequency_hz"].values == m.values).all()
    more = p.monte_carlo(samples=32, seed=11, jobs=2)
    assert more.samples == 32 and more.seed == 11
    assert more.metrics["mode1.frequency_hz"].values.shape == (32,)
    with pytest.raises(vibopt.Error):
        p.monte_carlo(samples=1)
    with pytest.raises(vibopt.Error):
        vibopt.load(problem_path("prism.problem")).monte_carlo()   # no tolerances:

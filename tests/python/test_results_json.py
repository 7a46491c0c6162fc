# tests/python/test_results_json.py: every number of engine.problem's results.json (the
# vibopt command's) is reachable from Python as a numpy value equal to the file's: the
# module's optimize() gives the same results.json, and its arrays agree with it.
import json
import os
import subprocess

import numpy as np
import pytest

import vibopt
from conftest import problem_path


def numbers(x, path=""):
    """(path, value) of every number of a parsed results.json, in order."""
    if isinstance(x, dict):
        for k, v in x.items():
            yield from numbers(v, path + "." + k)
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from numbers(v, "%s[%d]" % (path, i))
    elif isinstance(x, (int, float)) and not isinstance(x, bool):
        yield path, x


def reach(x, path):
    """The value at a path of numbers() in the module's json (an array element, a scalar)."""
    import re
    for part in re.findall(r"\.([^.\[]+)|\[(\d+)\]", path):
        key, idx = part
        x = x[key] if key else x[int(idx)]
    return x


def test_optimize_json_equals_command(command, engine_run, tmp_path):
    path = problem_path("engine.problem")
    out = subprocess.run([command, "--quiet", "--json", path], check=True,
                         capture_output=True, text=True, cwd=tmp_path).stdout
    want = json.loads(out)
    run = engine_run
    got = run.json
    assert run.feasible == want["feasible"]
    count = 0
    for p, v in numbers(want):
        g = reach(got, p)
        assert isinstance(g, (np.floating, np.integer)), (p, type(g))
        assert g == v, (p, g, v)
        count += 1
    assert count > 1000
    # the same keys and texts too: the whole file, numbers compared as numbers
    def plain(x):
        if isinstance(x, dict):
            return {k: plain(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [plain(v) for v in x]
        if isinstance(x, np.ndarray):
            return [plain(v) for v in x.tolist()]
        if isinstance(x, (np.floating, float)) and np.isnan(x):
            return None
        if isinstance(x, np.generic):
            return x.item()
        return x
    assert plain(got) == want
    # the hot attributes read the C structs: the same numbers to the file's 10 digits
    m = run.results.modes
    for i, jm in enumerate(want["modes"]):
        assert np.isclose(m.frequency_hz[i], jm["frequency_hz"], rtol=1e-9)
    assert run.results.json is not None and plain(run.results.json) == want
    # the optimum as a Problem: analysed again, the same modes as the run's final design
    again = run.problem.analyze()
    assert (again.modes.frequency_hz == m.frequency_hz).all()
    v = run.optimization.variables
    assert np.isclose(v["front-x"].final, want["optimization"]["variables"][0]["final"],
                      rtol=1e-9)
    assert run.initial is not None
    assert np.isclose(run.initial.modes.frequency_hz[0],
                      want["optimization"]["constraints_initial"][0]["value"], rtol=1e-9)


def test_optimize_same_for_any_jobs(engine, engine_run):
    a = engine.optimize(jobs=1)
    b = engine_run
    assert (a.results.modes.frequency_hz == b.results.modes.frequency_hz).all()
    assert a.optimization.evaluations == b.optimization.evaluations


def test_optimize_settings_from_code(engine):
    run = engine.optimize(algorithm="LN_SBPLX", starts=2, max_evaluations=600, seed=5)
    o = run.optimization
    assert "LN_SBPLX" in o.algorithm and o.starts == 2 and o.seed == 5
    assert o.evaluations <= 700
    assert "starts: 16" in engine.get_text("design.optimizer")   # the problem as it was
    with pytest.raises(vibopt.Error) as e:
        engine.optimize(algorithm="NOPE")
    assert e.value.key == "design.optimizer.algorithm"


def test_optimize_without_design_refused():
    p = vibopt.load(problem_path("prism.problem"))
    if p.has_design:
        return
    try:
        p.optimize()
    except vibopt.Error as e:
        assert "design" in str(e)
    else:
        raise AssertionError("optimize() without design: ran")

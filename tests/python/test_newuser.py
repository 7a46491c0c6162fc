# tests/python/test_newuser.py: what a new user of the module trips over, each refused
# loudly or done right instead of a silent wrong value or a crash: values that are not
# numbers, matrix-shaped values, unknown item attributes and hasattr(), empty problems,
# results arrays changed in place, the studies' optional arguments (None, an explicit 0, a
# seed that would wrap), design variables by an index too large, write() while another
# thread edits the problem, the notes of a write refused for a mirrored mount or a study
# variant that no longer fits, copy.copy(), del of an unknown item, items as a mapping,
# messages with the calls a Python user makes.
import copy
import threading
import time

import numpy as np
import pytest

import vibopt
from conftest import problem_path


def test_set_refuses_what_is_not_numbers(engine):
    fl = engine.mounts["front-left"]
    for bad in (None, ["200", "200", "400"], [True, True, True], [1j, 2, 3],
                [object(), 2, 3]):
        with pytest.raises(TypeError) as e:
            fl.stiffness = bad
        assert "mounts[front-left].stiffness" in str(e.value)
    with pytest.raises(TypeError):
        engine.bodies["engine"].mass = None        # was read as NaN: "expected finite"
    assert np.array_equal(fl.stiffness, [150e3, 150e3, 300e3])
    assert engine.bodies["engine"].mass == 250
    fl.stiffness = np.array([2, 2, 4], dtype=np.int16) * 100000   # integers are numbers
    assert np.array_equal(fl.stiffness, [2e5, 2e5, 4e5])


def test_set_takes_the_shape_it_reads(engine):
    # the inertia tensor as a 3 x 3 matrix, row by row, as get() gives it flat
    body = engine.bodies["engine"]
    tensor = np.diag([50.0, 90.0, 120.0])
    body.inertia = tensor
    assert np.array_equal(body.inertia.reshape(3, 3), tensor)
    # the travel as two rows: the negative-side limits, then the positive
    fl = engine.mounts["front-left"]
    fl.travel = np.array([[-0.01, -0.01, -0.005], [0.01, 0.01, 0.005]])
    assert np.array_equal(fl.travel, [-0.01, -0.01, -0.005, 0.01, 0.01, 0.005])
    with pytest.raises(vibopt.Error):
        fl.stiffness = np.ones((3, 3))             # nine numbers for three


def test_unknown_attribute_is_an_attribute_error(engine):
    fl = engine.mounts["front-left"]
    assert not hasattr(fl, "no_such_thing")
    assert getattr(fl, "curves", None) is None     # a structured key: text("curves")
    with pytest.raises(AttributeError) as e:
        fl.no_such_thing
    assert isinstance(e.value, vibopt.Error)       # and still the module's error
    assert "text('no_such_thing')" in str(e.value) and "stiffness" in str(e.value)
    with pytest.raises(AttributeError) as e:
        fl.stifness = [2e5, 2e5, 4e5]              # a typo: no new key, nothing changed
    assert "set_text('stifness', yaml)" in str(e.value)
    assert fl.stiffness[0] == 150e3
    assert "engine" in fl.text("body")


def test_empty_problem_refused():
    for make in (lambda: vibopt.load(None), lambda: vibopt.loads(None),
                 lambda: vibopt.Problem()):
        with pytest.raises(TypeError) as e:
            make()
        assert "vibopt.load" in str(e.value)
    # a problem made around __init__ is empty: a clear vibopt.Error (no SystemError from
    # numpy's LAPACK error handler, which the library's DSYEV call on no DOFs triggers)
    empty = vibopt.Problem.__new__(vibopt.Problem)
    for call in (empty.analyze, empty.sensitivity):
        with pytest.raises(vibopt.Error) as e:
            call()
        assert "empty" in str(e.value)


def test_results_arrays_are_read_only(engine):
    r = engine.analyze()
    m = r.modes
    f = m.frequency_hz
    with pytest.raises(ValueError):
        f[0] = 999.0
    assert m.frequency_hz[0] < 10                  # the record's cached array unchanged
    with pytest.raises(ValueError):
        r.static["weight"].deflection[0, 2] = 0
    with pytest.raises(ValueError):
        r.json["modes"][0]["ked"][0] = 0
    shifted = m.frequency_hz * 2                   # arithmetic gives writable copies
    shifted[0] = 1
    got = engine.mounts["front-left"].stiffness    # a problem's numbers are a fresh copy
    got[0] = 1
    assert engine.mounts["front-left"].stiffness[0] == 150e3


def test_monte_carlo_optional_arguments():
    p = vibopt.load(problem_path("engine-robust.problem"))
    base = p.monte_carlo()
    assert base.samples == 8 and base.seed == 7    # the file's robust: block
    same = p.monte_carlo(samples=None, seed=None)  # as the signature says
    assert np.array_equal(same.metrics["mode1.frequency_hz"].values,
                          base.metrics["mode1.frequency_hz"].values)
    assert p.monte_carlo(samples=np.int64(4), seed=np.uint32(3)).samples == 4
    # 0 meant "the file's" to the library: given explicitly it was seed 7, silently
    for kw in ({"seed": 0}, {"samples": 0}, {"seed": -1}, {"seed": 2**64 + 7},
               {"samples": 10**6}):
        with pytest.raises(vibopt.Error) as e:
            p.monte_carlo(**kw)
        assert "None: the file's" in str(e.value)
    with pytest.raises(TypeError):
        p.monte_carlo(samples=2.5)
    with pytest.raises(TypeError):
        p.monte_carlo(seed=True)


def test_doe_optional_arguments(engine):
    d = engine.doe(points=np.int64(5), seed=np.int64(3))
    assert d.x.shape == (5, 8) and d.seed == 3
    with pytest.raises(vibopt.Error):
        engine.doe(points=0)                       # was the file's 100 points, silently
    with pytest.raises(vibopt.Error):
        engine.doe(points=4, seed=-1)
    assert engine.doe(points=None, seed=None).x.shape == (100, 8)


def test_design_variable_index(engine):
    with pytest.raises(IndexError) as e:
        engine.variable_get(2**70)
    assert "-1" not in str(e.value)
    with pytest.raises(KeyError):
        engine.variable_get(True)                  # not the index 1
    assert engine.variable_get(1) == pytest.approx(0.18)


def test_write_while_another_thread_edits(tmp_path):
    # write() runs with the GIL released; an edit meanwhile changed the problem under it
    # (now it writes a copy). Before, a write failed with a stray "bad input" in about
    # half of these 1.5 s runs: a race, so this test can only catch it often, not always.
    p = vibopt.load(problem_path("engine.problem"))
    path = str(tmp_path / "race.problem")
    errors, stop = [], time.time() + 1.5

    def writer():
        while time.time() < stop:
            try:
                p.write(path)
            except vibopt.Error as e:
                errors.append(str(e))

    def editor():
        while time.time() < stop:
            p.mounts.add("{name: extra, body: engine, position: [0, 0, -100], "
                         "stiffness: [100, 100, 100]}")
            del p.mounts["extra"]
    threads = [threading.Thread(target=writer), threading.Thread(target=editor)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert vibopt.load(path).mounts.names()[:4] == p.mounts.names()[:4]


def test_write_refused_for_a_mirrored_mount_names_the_variable(engine, tmp_path):
    engine.mounts["front-left"].position = [0.25, 0.18, -0.06]
    path = tmp_path / "moved.problem"
    with pytest.raises(vibopt.Error) as e:
        engine.write(str(path))
    assert e.value.key == "design.variables[0].mounts"
    assert not path.exists()
    notes = " ".join(getattr(e.value, "__notes__", []))
    assert "p.variables['front-x']" in notes and "nothing was written" in notes
    engine.variables["front-x"] = 0.25             # the fix the note says
    engine.write(str(path))
    assert vibopt.load(str(path)).mounts["front-right"].position[0] == pytest.approx(0.25)


def test_copy_module(engine):
    for c in (copy.copy(engine), copy.deepcopy(engine)):
        assert isinstance(c, vibopt.Problem) and c.text() == engine.text()
        c.mounts["rear-left"].stiffness = [1e5, 1e5, 2e5]
        assert engine.mounts["rear-left"].stiffness[0] == 150e3


def test_del_of_an_unknown_item_is_a_key_error(engine):
    with pytest.raises(KeyError):
        del engine.mounts["nowhere"]               # as a dict says it (was vibopt.Error)
    with pytest.raises(KeyError):
        del engine.loads["nowhere"]
    assert len(engine.mounts) == 4


def test_messages_in_python_words(engine):
    # e.key is a key path or None, never a C function name; the C names become the calls
    with pytest.raises(vibopt.Error) as e:
        engine.monte_carlo()                       # engine.problem has no tolerances:
    assert e.value.key is None and str(e.value).startswith("monte_carlo(): ")
    with pytest.raises(vibopt.Error) as e:
        engine.doe(method="nope")
    assert e.value.key is None and str(e.value).startswith("doe(): ")
    with pytest.raises(vibopt.Error) as e:
        vibopt.load(problem_path("prism.problem")).optimize()
    assert e.value.key is None
    with pytest.raises(vibopt.Error) as e:
        engine.get("mounts[front-left].curves")
    assert e.value.key == "mounts[front-left].curves"
    assert "vibopt_problem" not in str(e.value) and "get_text()" in str(e.value)


def test_items_are_a_mapping(engine):
    m = engine.mounts
    assert m.get("nowhere") is None and m.get("front-left") == m["front-left"]
    assert list(m.keys()) == ["front-left", "front-right", "rear-left", "rear-right"]
    assert [n for n, item in m.items()] == list(m)
    assert all(isinstance(v, vibopt.Item) for v in m.values())
    assert {m["front-left"], m["front-left"]} == {m["front-left"]}
    assert m["front-left"] != engine.copy().mounts["front-left"]   # another problem


def test_write_refused_for_a_study_variant_says_how(tmp_path):
    # engine-study's real-mounts variant gives front-left a 300 N/mm curve: a stiffer
    # front-left (an optimum's EM-350) makes the variant, so the file, invalid
    p = vibopt.load(problem_path("engine-study.problem"))
    p.mounts["front-left"].stiffness = [350e3, 350e3, 700e3]
    path = tmp_path / "stiffer.problem"
    with pytest.raises(vibopt.Error) as e:
        p.write(str(path))
    assert e.value.key.startswith("study.variants[")
    assert "p.set_text('study', '~')" in " ".join(getattr(e.value, "__notes__", []))
    p.set_text("study", "~")
    p.write(str(path))
    assert vibopt.load(str(path)).mounts["front-left"].stiffness[2] == 700e3

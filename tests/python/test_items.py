# tests/python/test_items.py: a problem's items by name (Problem.mounts["front-left"] and
# its settable attributes, bodies, load cases), get/set by key path, and what the
# by-name library API adds (text, write, set_text, add, remove).
import numpy as np
import pytest

import vibopt
from conftest import problem_path


def test_mount_attributes(engine):
    fl = engine.mounts["front-left"]
    assert fl.name == "front-left"
    assert np.allclose(fl.position, [0.22, 0.18, -0.06])
    assert np.allclose(fl.stiffness, [150e3, 150e3, 300e3])
    assert np.allclose(fl.damping, [300, 300, 600])
    # the travel per side: rebound (negative) u v w, then jounce u v w
    assert np.allclose(fl.travel, [-0.009, -0.009, -0.006, 0.009, 0.009, 0.006])
    assert np.allclose(fl.orientation, [0, 0, 0])
    assert fl.loss_factor == 0
    before = engine.analyze().modes.frequency_hz
    fl.stiffness = [300e3, 300e3, 600e3]
    assert np.allclose(fl.stiffness, [300e3, 300e3, 600e3])
    after = engine.analyze().modes.frequency_hz
    assert (after > before - 1e-12).all() and (after > before).any()
    fl.loss_factor = 0.1
    assert engine.get("mounts[front-left].loss_factor") == 0.1
    fl.orientation = np.radians([0, 10, 0])
    assert np.allclose(engine.get("mounts[front-left].orientation"), np.radians([0, 10, 0]))


def test_bad_values_refused_problem_unchanged(engine):
    fl = engine.mounts["front-left"]
    with pytest.raises(vibopt.Error) as e:
        fl.stiffness = [1e5, float("nan"), 1e5]
    assert "front-left" in str(e.value)
    assert np.allclose(fl.stiffness, [150e3, 150e3, 300e3])
    with pytest.raises(vibopt.Error):
        fl.stiffness = [1e5, 1e5]          # three numbers
    with pytest.raises(vibopt.Error):
        fl.position = [2000.0, 0, 0]       # beyond the plausibility limit (1 km)
    assert np.allclose(fl.position, [0.22, 0.18, -0.06])
    with pytest.raises(KeyError):
        engine.mounts["nowhere"]
    with pytest.raises(vibopt.Error):
        engine.get("mounts[nowhere].stiffness")
    with pytest.raises(vibopt.Error):
        fl.no_such_thing


def test_copy_is_independent(engine):
    c = engine.copy()
    c.mounts["rear-left"].stiffness = [1e5, 1e5, 2e5]
    assert np.allclose(engine.mounts["rear-left"].stiffness, [150e3, 150e3, 300e3])
    assert isinstance(c, vibopt.Problem)


def test_bodies_and_loads(engine):
    e = engine.bodies["engine"]
    assert e.mass == 250
    assert np.allclose(e.cog, [0, 0, 0])
    e.mass = 300
    assert engine.get("bodies[engine].mass") == 300
    assert list(engine.loads) == ["weight"]


def test_set_changes_one_mount_only(engine):
    # front-x links front-left and front-right (a mirror design variable): the setter
    # moves the one mount named, variable_set moves both
    engine.mounts["front-left"].position = [0.25, 0.18, -0.06]
    assert np.allclose(engine.mounts["front-right"].position, [0.22, -0.18, -0.06])
    engine.variable_set("front-x", 0.27)
    assert engine.mounts["front-left"].position[0] == pytest.approx(0.27)
    assert engine.mounts["front-right"].position[0] == pytest.approx(0.27)
    assert list(engine.variables)[:2] == ["front-x", "front-y"]
    engine.variables["front-y"] = 0.2      # the mirror: front-right's y is -0.2
    assert engine.variables["front-y"] == pytest.approx(0.2)
    assert engine.mounts["front-right"].position[1] == pytest.approx(-0.2)
    with pytest.raises(vibopt.Error):
        engine.variables["front-y"] = 10.0     # outside [min, max]
    with pytest.raises(KeyError):
        engine.variables["nowhere"]


def test_write_text_roundtrip(engine, tmp_path):
    engine.mounts["front-left"].stiffness = [2e5, 2e5, 4e5]
    path = tmp_path / "changed.problem"
    engine.write(str(path))
    back = vibopt.load(str(path))
    assert np.allclose(back.mounts["front-left"].stiffness, [2e5, 2e5, 4e5])
    assert (back.analyze().modes.frequency_hz == engine.analyze().modes.frequency_hz).all()
    assert "front-left" in engine.text()


def test_add_remove_set_text(engine):
    engine.mounts.add("{name: extra, body: engine, position: [0, 0, -0.1], "
                      "stiffness: [1e5, 1e5, 1e5]}")
    assert "extra" in engine.mounts
    assert engine.analyze().modes.frequency_hz[0] > 0
    del engine.mounts["extra"]
    assert "extra" not in engine.mounts
    engine.set_text("mounts[front-left].stiffness", "[200, 200, 400]")
    assert np.allclose(engine.mounts["front-left"].stiffness, [2e5, 2e5, 4e5])
    with pytest.raises(vibopt.Error) as e:
        engine.set_text("mounts[front-left].stiffness", "[a, b]")
    assert e.value.key is not None and e.value.line is not None


def test_optimum_written_in_one_call(engine_run, tmp_path):
    run = engine_run
    path = tmp_path / "optimum.problem"
    run.problem.write(str(path))
    back = vibopt.load(str(path))
    assert np.allclose(back.analyze().modes.frequency_hz, run.results.modes.frequency_hz,
                       rtol=1e-12)

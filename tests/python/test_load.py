# tests/python/test_load.py: vibopt.load and vibopt.loads, the Problem's names, and
# vibopt.Error carrying FILE:LINE:COLUMN and the key of the library's message.
import pytest

import vibopt
from conftest import problem_path


def test_load_names(engine):
    assert engine.name == "engine"
    assert engine.names("mounts") == ["front-left", "front-right", "rear-left", "rear-right"]
    assert engine.names("bodies") == ["engine"]
    assert engine.names("loads") == ["weight"]
    assert engine.dofs == ["engine.x", "engine.y", "engine.z", "engine.rx", "engine.ry",
                           "engine.rz"]
    assert engine.has_design
    assert list(engine.mounts) == engine.names("mounts")
    assert "front-left" in engine.mounts and "nowhere" not in engine.mounts
    assert isinstance(engine, vibopt.Problem)


def test_loads_equals_load(engine, engine_text):
    q = vibopt.loads(engine_text, filename=problem_path("engine.problem"))
    a, b = engine.analyze(), q.analyze()
    assert (a.modes.frequency_hz == b.modes.frequency_hz).all()


def test_error_located():
    text = "vibopt: 1\nname: x\nbodies:\n  - name: b\n    mass: -3 kg\n"
    with pytest.raises(vibopt.Error) as e:
        vibopt.loads(text, filename="bad.problem")
    err = e.value
    assert isinstance(err, Exception)
    assert err.file == "bad.problem"
    assert err.line == 5 and err.column > 0
    assert err.key == "bodies[0].mass"
    assert err.status == "EINPUT"
    assert str(err).startswith("bad.problem:5:")
    assert err.message == str(err)


def test_error_missing_file(tmp_path):
    with pytest.raises(vibopt.Error) as e:
        vibopt.load(str(tmp_path / "none.problem"))
    assert e.value.status in ("EIO", "EINPUT")
    assert "none.problem" in str(e.value)
    assert e.value.key is None and e.value.line is None


def test_error_key_without_location(engine):
    with pytest.raises(vibopt.Error) as e:
        engine.set("mounts[front-left].stiffness", [-1.0, 1e5, 1e5])
    assert e.value.key == "mounts[front-left].stiffness"
    assert e.value.file is None and e.value.line is None
    assert e.value.status == "EARG"


def test_help_is_useful():
    for obj in (vibopt, vibopt.Problem, vibopt.Problem.analyze, vibopt.Problem.optimize,
                vibopt.Problem.monte_carlo, vibopt.Problem.sensitivity, vibopt.Problem.doe,
                vibopt.Problem.write, vibopt.Problem.set, vibopt.Problem.get, vibopt.Results,
                vibopt.Results.modes, vibopt.Results.json, vibopt.Run, vibopt.load,
                vibopt.loads, vibopt.Error, vibopt.Item, vibopt.Items):
        assert obj.__doc__ and len(obj.__doc__) > 20, obj


def test_error_non_utf8_file_name(tmp_path):
    path = tmp_path / b"bad\xff.problem".decode("utf-8", "surrogateescape")
    path.write_text("vibopt: 1\nname: x\nbodies: 3\n")
    with pytest.raises(vibopt.Error) as e:
        vibopt.load(str(path))
    assert e.value.line == 3 and e.value.key == "bodies"
    assert e.value.file.endswith("bad\ufffd.problem")


def test_load_path_like():
    import pathlib
    p = vibopt.load(pathlib.Path(problem_path("prism.problem")))
    assert p.name and p.analyze(analyses="modes").modes.frequency_hz.size == len(p.dofs)

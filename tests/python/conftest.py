# tests/python/conftest.py: what the module's tests share: the repository root, the module
# from build/python (make python), the example problems and the vibopt command.
import os
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.path.join(ROOT, "build", "python")
if BUILD not in sys.path:
    sys.path.insert(0, BUILD)

import vibopt  # noqa: E402


def problem_path(name):
    return os.path.join(ROOT, "problems", name)


@pytest.fixture
def engine():
    return vibopt.load(problem_path("engine.problem"))


@pytest.fixture(scope="session")
def engine_run():
    """One optimisation of engine.problem (jobs=2) for the tests that read a Run."""
    return vibopt.load(problem_path("engine.problem")).optimize(jobs=2)


@pytest.fixture
def engine_text():
    with open(problem_path("engine.problem"), encoding="utf-8") as f:
        return f.read()


@pytest.fixture
def command():
    """The vibopt command of this tree (tests/cli/python.sh passes it as VIBOPT)."""
    return os.path.abspath(os.environ.get("VIBOPT", os.path.join(ROOT, "vibopt")))

"""Shared fixtures: the shipped descriptions, generated and built once per test session."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from hexgen.build.model import build_model
from hexgen.description import load_robot

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
PAPER = CONFIGS / "hexapod_paper.toml"
QUADRUPED = CONFIGS / "quadruped_4dof.toml"


def build_library(config: Path, folder: Path) -> tuple:
    robot = load_robot(config)
    return (robot, *build_model(robot, folder))


@pytest.fixture(scope="session")
def paper(tmp_path_factory):
    """(robot, generated folder, loaded library) of the paper's hexapod."""
    return build_library(PAPER, tmp_path_factory.mktemp("paper"))


@pytest.fixture(scope="session")
def quadruped(tmp_path_factory):
    return build_library(QUADRUPED, tmp_path_factory.mktemp("quadruped"))


@pytest.fixture(params=["paper", "quadruped"])
def any_robot(request):
    return request.getfixturevalue(request.param)


def hexgen_cli_env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT / "generator") + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _system_deps():
    """tools/system_deps.py, the one table of system packages (it runs before the venv, so it is no package)."""
    import importlib.util
    import sys
    if "system_deps" not in sys.modules:
        spec = importlib.util.spec_from_file_location("system_deps", ROOT / "tools" / "system_deps.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules["system_deps"] = module     # dataclasses look their module up there
        spec.loader.exec_module(module)
    return sys.modules["system_deps"]


def require_system(*packages: str) -> None:
    """Stop a test whose system packages are missing: a failure where `make test` provisions them (Debian:
    apt-get exists, so the set-up step should have installed them), a skip naming the package elsewhere."""
    deps = _system_deps()
    table = {n.package: n for group in deps.GROUPS.values() for n in group}
    absent = [p for p in packages if not table[p].present()]
    if not absent:
        return
    message = (f"needs {', '.join(table[p].what for p in absent)}: Debian package {' '.join(absent)} "
               f"(`make test` installs it, or: apt-get install {' '.join(absent)})")
    if shutil.which("apt-get") is not None:
        pytest.fail(message + "; run the suite through `make test`, which installs it first")
    pytest.skip(message)


def eigen_include() -> Path:
    """Eigen's headers from the package index (cmeel-eigen, in the test extra): no system package."""
    import sysconfig
    candidates = [Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "include" / "eigen3",
                  Path("/usr/include/eigen3")]
    for path in candidates:
        if (path / "Eigen" / "Core").exists():
            return path
    pytest.fail("Eigen headers missing: pip install cmeel-eigen (part of hexgen's test extra: "
                "pip install -e '.[test]', which make test runs)")


def pytest_report_collectionfinish(config, items):
    return f"hexgen: running {len(items)} tests (the first ones generate and build both robots' C, ~20 s)"

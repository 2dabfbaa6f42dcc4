"""Shared fixtures: the shipped descriptions, generated and built once per test session."""

from __future__ import annotations

import importlib.metadata
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from hexgen.toolchain.model import build_model
from hexgen.description import load_robot

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
PAPER = CONFIGS / "hexapod_paper.toml"
QUADRUPED = CONFIGS / "quadruped_4dof.toml"


def build_library(config: Path, folder: Path) -> tuple:
    """(robot, generated folder, library), with the full-robot regressor (tests/test_robot_regressor.py)."""
    robot = load_robot(config)
    return (robot, *build_model(robot, folder, robot_regressor=True))


@pytest.fixture(scope="session")
def paper(tmp_path_factory):
    """(robot, generated folder, loaded library) of the paper's hexapod."""
    return build_library(PAPER, tmp_path_factory.mktemp("paper"))


@pytest.fixture(scope="session")
def quadruped(tmp_path_factory):
    return build_library(QUADRUPED, tmp_path_factory.mktemp("quadruped"))


def _perturbed_prior(robot, path, seed=42):
    """masses x(1 +- 20 %), centres of mass +- 1 cm, inertias x(1 +- 30 %), rotor inertias x(1 +- 50 %)."""
    from hexgen.identify.bench import perturbed_description
    path.write_text(perturbed_description(PAPER.read_text(), robot, seed))
    return load_robot(path)


@pytest.fixture(scope="session")
def bench(paper, tmp_path_factory):
    """(truth, prior robot, folder): the paper's hexapod as the truth, a perturbed prior.toml, its planned
    excitation exc.npz and the MuJoCo bench's log of it bench.npz in folder (tests/test_identify.py, and the
    installed wheel's identify in tests/test_install.py)."""
    from hexgen.cli import main
    from hexgen.identify.bench import bench_log
    from hexgen.identify.excitation import Excitation
    truth, _, _ = paper
    folder = tmp_path_factory.mktemp("identify")
    prior = _perturbed_prior(truth, folder / "prior.toml")
    assert main(["identify", str(folder / "prior.toml"), "--plan-excitation", "-o", str(folder / "exc.npz"), "-q"]) == 0
    z = np.load(folder / "exc.npz")
    trajs = [Excitation(float(z["period"]), z["centre"][j], z["a"][j], z["b"][j]) for j in range(truth.num_legs)]
    q, _, _ = trajs[0].at(z["t"])
    lower = [jt.lower.radians for jt in truth.legs[0].model.joints]
    upper = [jt.upper.radians for jt in truth.legs[0].model.joints]
    assert np.all(q >= np.array(lower)) and np.all(q <= np.array(upper))          # within the limits
    _, prior_lib = build_model(prior, folder / "prior_lib")
    log = bench_log(truth, lambda j, q, qd, qdd, g: prior_lib.leg_inverse_dynamics(j, q, qd, qdd, g, np.zeros(3)),
                    trajs, duration=20.0)
    np.savez(folder / "bench.npz", **log)
    return truth, prior, folder


# Every legged robot of example-robot-data whose legs are serial revolute chains (the others have arms,
# heads or a branching torso: they import with --legs, see test_limbs_that_are_not_legs).
REAL_ROBOTS = {
    "a1": "a1_description/urdf/a1.urdf",
    "anymal_b": "anymal_b_simple_description/robots/anymal.urdf",
    "anymal_c": "anymal_c_simple_description/urdf/anymal.urdf",
    "b1": "b1_description/urdf/b1.urdf",
    "bolt": "bolt_description/robots/bolt.urdf",
    "go1": "go1_description/urdf/go1.urdf",
    "go2": "go2_description/urdf/go2.urdf",
    "hyq": "hyq_description/robots/hyq_no_sensors.urdf",
    "laikago": "laikago_description/urdf/laikago.urdf",
    "quadruped": "quadruped_description/urdf/quadruped.urdf",
    "solo8": "solo_description/robots/solo.urdf",
    "solo12": "solo_description/robots/solo12.urdf",
}


def robots_folder() -> Path:
    """The URDFs of the installed example-robot-data package (test data from the package index)."""
    return Path(importlib.metadata.distribution("example-robot-data").locate_file("cmeel.prefix/share/example-robot-data/robots"))


def _imported(tmp_path_factory, name):
    """(robot, generated folder, library) of a real robot imported by `hexgen import` from its URDF."""
    from hexgen.cli import main
    folder = tmp_path_factory.mktemp(name)
    toml = folder / f"{name}.toml"
    assert main(["import", str(robots_folder() / REAL_ROBOTS[name]), "-o", str(toml), "-q"]) == 0
    robot = load_robot(toml)
    return (robot, *build_model(robot, folder / "lib", robot_regressor=True))


@pytest.fixture(scope="session")
def a1(tmp_path_factory):
    """Unitree A1 imported from example-robot-data's URDF."""
    return _imported(tmp_path_factory, "a1")


@pytest.fixture(scope="session")
def solo12(tmp_path_factory):
    return _imported(tmp_path_factory, "solo12")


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

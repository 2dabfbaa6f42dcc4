"""What a user installs: the wheel, built from this tree, installed into a clean virtual env (no source tree,
no editable link, only the wheel's declared dependencies from pip), and every command's main path run from
there. The rest of the suite imports the editable tree, so only this test sees a package left out of the
wheel (hexgen.identify once was) or a dependency a default command needs but the install lacks (scipy once
was)."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from conftest import CONFIGS, QUADRUPED, REAL_ROBOTS, ROOT, robots_folder

# The extras a user installs for the commands below: the URDF parser and the simulation (MuJoCo, plots).
EXTRAS = "urdf,sim"


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation", "-w", str(out),
                    str(ROOT)], check=True, cwd=out)
    (found,) = out.glob("hexgen-*.whl")
    return found


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """The bin folder of a clean venv with the wheel and its dependencies (pip's cache makes this ~1 min)."""
    venv = tmp_path_factory.mktemp("venv") / "env"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", "--no-compile",
                    "--disable-pip-version-check", "-c", str(ROOT / "constraints.txt"), f"{wheel}[{EXTRAS}]"],
                   check=True, cwd=venv)
    return venv / "bin"


def _source_packages() -> set[str]:
    base = ROOT / "generator"
    return {str(p.parent.relative_to(base)).replace(os.sep, ".") for p in base.rglob("__init__.py")}


def test_the_wheel_ships_every_package_the_templates_and_the_runtime(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = {n.rsplit("/", 1)[0].replace("/", ".") for n in names if n.endswith("/__init__.py")}
    assert _source_packages() <= shipped, sorted(_source_packages() - shipped)
    for name in ("hexgen.h.j2", "hx_control.c.j2", "hx_control.h.j2", "hx_fdp.c.j2"):
        assert f"hexgen/templates/{name}" in names, name
    assert "hexgen/c_runtime/Makefile" in names
    for name in ("fw_vectors.c", "fw_io.h", "fw_io_semihost.c", "startup_cortex_m.c", "cortex_m.ld", "fw_fuzz.c",
                 "fw_footprint.c"):
        assert f"hexgen/c_runtime/firmware/{name}" in names, name
    assert any(n.startswith("hexgen/c_runtime/firmware/fuzz_regressions/") and n.endswith(".bin") for n in names)


def _run(bin_dir: Path, cwd: Path, *args: str, expect: int = 0) -> str:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    res = subprocess.run([str(bin_dir / "hexgen"), *args], cwd=cwd, env=env, capture_output=True, text=True)
    assert res.returncode == expect, f"hexgen {' '.join(args)} -> {res.returncode}\n{res.stdout}\n{res.stderr}"
    assert "Traceback" not in res.stderr and "internal error" not in res.stderr, res.stderr
    return res.stdout + res.stderr


def test_every_command_runs_from_the_installed_wheel(installed, bench, tmp_path):
    """info, generate, build, verify, export, import, identify, simulate (a crawl and a trot): each exits 0 from the
    clean install,
    run outside the source tree, and what it wrote is read back. identify fits the paper hexapod's bench log of
    tests/test_identify.py (planning an excitation takes minutes; the editable tree's test plans that one)."""
    where = subprocess.run([str(installed / "python"), "-c", "import hexgen; print(hexgen.__file__)"], cwd=tmp_path,
                           capture_output=True, text=True, check=True).stdout
    assert str(installed.parent) in where and str(ROOT) not in where, where
    run = lambda *a, **k: _run(installed, tmp_path, *a, **k)   # noqa: E731
    assert "legs" in run("info", str(QUADRUPED))
    run("generate", str(QUADRUPED), "-o", "gen", "-q")
    run("build", "gen", "-q")
    assert (tmp_path / "gen" / "build" / "libhexgen.so").exists()
    table = run("verify", str(QUADRUPED), "--samples", "10", "-q")
    assert "FAIL" not in table and "MuJoCo" in table, table
    run("export", str(QUADRUPED), "--format", "urdf", "-o", "q.urdf")
    run("export", str(QUADRUPED), "--format", "mjcf", "-o", "q.xml")
    run("import", str(robots_folder() / REAL_ROBOTS["solo12"]), "-o", "solo12.toml", "-q")
    assert "[urdf]" in (tmp_path / "solo12.toml").read_text()
    _, _, bench_folder = bench
    run("identify", str(bench_folder / "prior.toml"), str(bench_folder / "bench.npz"), "-o", "identified.toml", "-q")
    assert "identified by `hexgen identify`" in (tmp_path / "identified.toml").read_text()
    # the default walk as it is (15 s simulated): --duration 1 squeezes both crawl cycles into 1 s, and the
    # fallback periods of the mid-walk phase change (78 at t = 7.5 s of the 15 s walk, 0.5 %) are then 7 %
    out = run("simulate", str(CONFIGS / "hexapod_paper.toml"), "--scenario", str(CONFIGS / "crawl_paper.toml"),
              "-o", "sim", "-q")
    assert "outcome: completed" in out, out
    assert (tmp_path / "sim" / "summary.json").exists() and list((tmp_path / "sim").glob("*.png"))
    # the dynamic gait: Solo12 (imported above, from its original URDF) trots on the generated MPC for 3 s
    out = run("simulate", "solo12.toml", "--scenario", str(CONFIGS / "trot_solo12.toml"), "--duration", "3", "-o", "trot",
              "-q")
    assert "completed: 3 s of trot" in out and "MISS" not in out, out
    assert (tmp_path / "trot" / "velocity.png").exists() and (tmp_path / "trot" / "log.npz").exists()


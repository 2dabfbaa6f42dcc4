"""Properties of the generated C: warning-free C99, no heap, C++/Eigen header, determinism, freshness."""

from __future__ import annotations

import filecmp
import subprocess
import sys
from pathlib import Path

import pytest

from hexgen.toolchain import runtime_dir
from hexgen.description import load_robot
from hexgen.emit.generate import generate

from conftest import PAPER, QUADRUPED, ROOT, eigen_include, hexgen_cli_env, require_system

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wshadow", "-Wstrict-prototypes"]


def _compile(src: Path, gen: Path, out: Path, extra=()):
    cmd = ["cc", *STRICT, *extra, f"-I{gen}", f"-I{runtime_dir()}", "-c", str(src), "-o", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def all_sources(gen: Path) -> list[Path]:
    """Every C file a build compiles: the generated ones (sources.mk) and the runtime's."""
    listed = next(line for line in (gen / "sources.mk").read_text().splitlines() if line.startswith("HX_GENERATED_SOURCES"))
    generated = [gen / name for name in listed.split(":=")[1].split()]
    runtime = next(line for line in (runtime_dir() / "Makefile").read_text().splitlines() if line.startswith("RUNTIME_SOURCES"))
    return generated + [runtime_dir() / name for name in runtime.split(":=")[1].split()]


@pytest.mark.parametrize("opt", ["-O0", "-O2"])
def test_generated_sources_compile_warning_free(any_robot, tmp_path, opt):
    _, gen, _ = any_robot
    assert {"hx_fdp.c", "hx_control.c"} <= {p.name for p in all_sources(gen)}
    for src in all_sources(gen):
        _compile(src, gen, tmp_path / (src.stem + ".o"), [opt])


def test_no_heap_and_no_mutable_globals(any_robot, tmp_path):
    _, gen, _ = any_robot
    for src in all_sources(gen):
        obj = tmp_path / (src.stem + ".o")
        _compile(src, gen, obj, ["-O2"])
        syms = subprocess.run(["nm", str(obj)], capture_output=True, text=True, check=True).stdout
        undefined = {line.split()[-1] for line in syms.splitlines() if " U " in line}
        assert not undefined & {"malloc", "calloc", "realloc", "free", "sbrk", "aligned_alloc"}, undefined
        # a symbol in a writable section would be shared mutable state; .data.rel.ro (const tables of
        # function pointers under -fPIC) is read-only once relocated
        table = subprocess.run(["objdump", "-t", str(obj)], capture_output=True, text=True, check=True).stdout
        writable = [line for line in table.splitlines()
                    if any(f" {sec}" in line for sec in (".data\t", ".bss\t", ".data.", ".bss."))
                    and ".data.rel.ro" not in line and " d  " not in line]   # skip section symbols
        assert not writable, writable


def test_cpp_eigen_header_compiles_and_runs(paper, tmp_path):
    robot, gen, lib = paper
    require_system("g++")
    eigen = eigen_include()
    main = tmp_path / "main.cpp"
    main.write_text("""
#include <cstdio>
#include "hexgen.hpp"
int main() {
  hexgen::LegVector q(0.1, -0.3, 1.8);
  hexgen::Vector3 p;
  hexgen::LegJacobian J;
  if (hexgen::leg_fk(0, q, p) != HX_OK || hexgen::leg_jacobian(0, q, J) != HX_OK) return 1;
  std::printf("%.17g %.17g %.17g %.17g\\n", p[0], p[1], p[2], J(2, 1));
  return 0;
}
""")
    build = tmp_path / "b"
    subprocess.run(["make", "-s", "-C", str(runtime_dir()), f"GEN={gen}", f"OUT={build}"], check=True)
    exe = tmp_path / "main"
    proc = subprocess.run(["g++", "-std=c++14", "-Wall", "-Wextra", "-Werror", "-pedantic", f"-I{gen}", f"-I{eigen}",
                           str(main), str(build / "libhexgen.a"), "-lm", "-o", str(exe)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split()
    import numpy as np
    from hexgen.check.reference import LegReference
    ref = LegReference(robot.legs[0])
    q = np.array([0.1, -0.3, 1.8])
    assert np.allclose([float(x) for x in out[:3]], ref.fk(q), rtol=0, atol=1e-15)
    assert float(out[3]) == pytest.approx(ref.jacobian(q)[2, 1], abs=1e-15)


def test_regeneration_is_byte_identical_across_processes(tmp_path):
    """Two fresh interpreters with different hash seeds write the same bytes."""
    outs = []
    for seed in ("1", "12345"):
        env = hexgen_cli_env()
        env["PYTHONHASHSEED"] = seed
        out = tmp_path / f"gen{seed}"
        subprocess.run([sys.executable, "-m", "hexgen.cli", "generate", str(QUADRUPED), "-o", str(out), "-q"],
                       check=True, env=env)
        outs.append(out)
    cmp = filecmp.dircmp(outs[0], outs[1])
    assert not cmp.diff_files and not cmp.left_only and not cmp.right_only, cmp.diff_files


def test_checked_in_generated_folder_is_current():
    """generated/ must be exactly what the generator writes for the default robot today (make regenerate)."""
    files = generate(load_robot(PAPER), robot_regressor=True).files
    folder = ROOT / "generated"
    on_disk = sorted(p.name for p in folder.iterdir())
    assert on_disk == sorted(files), "generated/ has missing or extra files: run `make regenerate`"
    stale = [name for name, text in files.items() if (folder / name).read_text() != text]
    assert not stale, f"generated/ is stale ({stale}): run `make regenerate`"


def test_generation_time_and_op_counts_are_reported(tmp_path):
    result = generate(load_robot(PAPER))
    c = result.files["hx_kernels.c"]
    for k in result.kernels:
        assert f"{k.c_name}" in c and k.ops.summary() in c
        assert k.ops.total > 0
    assert "| `hxk_paper_leg_mass_matrix` |" in result.files["REPORT.md"]

"""Command line: generate -> build -> verify, export, and the output-folder rules."""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET


from conftest import PAPER, QUADRUPED, hexgen_cli_env


def run(*args, check=True):
    proc = subprocess.run([sys.executable, "-m", "hexgen.cli", *map(str, args)], capture_output=True, text=True,
                          env=hexgen_cli_env())
    if check:
        assert proc.returncode == 0, proc.stderr + proc.stdout
    return proc


def test_generate_build_verify(tmp_path):
    gen = tmp_path / "gen"
    proc = run("generate", QUADRUPED, "-o", gen)
    from hexgen.emit.render import OUTPUTS
    written = sorted(p.name for p in gen.iterdir())
    assert "deriving leg model" in proc.stderr and f"wrote {len(written)} files" in proc.stderr
    assert written == sorted([*OUTPUTS, "hexgen.json"])
    run("build", gen, "-o", tmp_path / "lib")
    assert (tmp_path / "lib" / "libhexgen.a").exists() and (tmp_path / "lib" / "libhexgen.so").exists()
    proc = run("verify", QUADRUPED, "--generated", gen, "--samples", "5", "--json", tmp_path / "v.json")
    assert "0 failed" in proc.stdout and (tmp_path / "v.json").exists()


def test_standard_parameters_derivation_is_verified_too(tmp_path):
    """--standard-parameters (the textbook derivation, for comparison) must pass the same independent
    checks as the default base-parameter one, and say which it is."""
    gen = tmp_path / "gen"
    run("generate", PAPER, "-o", gen, "-q", "--standard-parameters")
    report = (gen / "REPORT.md").read_text()
    assert "derived from the description's standard inertial parameters" in report
    assert "| `hxk_paper_leg_mass_matrix` | joint-space inertia matrix from the kinetic energy, with motor inertias | 30 |" in report
    proc = run("verify", PAPER, "--generated", gen, "--samples", "5")
    assert "0 failed" in proc.stdout


def test_generate_replaces_its_own_output_but_not_a_foreign_folder(tmp_path):
    gen = tmp_path / "gen"
    run("generate", PAPER, "-o", gen, "-q")
    run("generate", PAPER, "-o", gen, "-q")          # a hexgen folder is replaced whole
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    proc = run("generate", PAPER, "-o", foreign, check=False)
    assert proc.returncode == 2 and "not written by hexgen" in proc.stderr
    assert (foreign / "notes.txt").read_text() == "keep me" and len(list(foreign.iterdir())) == 1


def test_export_urdf_and_mjcf(tmp_path):
    import mujoco
    urdf, mjcf = tmp_path / "r.urdf", tmp_path / "r.xml"
    run("export", PAPER, "--format", "urdf", "-o", urdf)
    root = ET.parse(urdf).getroot()
    assert len([j for j in root.iter("joint") if j.get("type") == "revolute"]) == 18
    run("export", PAPER, "--format", "mjcf", "-o", mjcf)
    model = mujoco.MjModel.from_xml_path(str(mjcf))
    assert model.nq == 7 + 18 and model.nu == 18


def test_info(tmp_path):
    proc = run("info", QUADRUPED)
    assert "4 legs x 4 revolute joints" in proc.stdout and "analytic IK: no" in proc.stdout


def test_verify_exits_nonzero_on_mismatch(tmp_path):
    """`hexgen verify --generated` against a different description must fail (exit 1)."""
    gen = tmp_path / "gen"
    text = PAPER.read_text().replace('mass = "0.03 kg"', 'mass = "0.05 kg"')
    other = tmp_path / "heavier.toml"
    other.write_text(text)
    run("generate", other, "-o", gen, "-q")
    proc = run("verify", PAPER, "--generated", gen, "--samples", "3", "-q", check=False)
    assert proc.returncode == 1 and "FAIL" in proc.stdout

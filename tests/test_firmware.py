"""Firmware targets: the generated code cross-built for Cortex-M4F (float), Cortex-M7 (double) and
aarch64, run in QEMU on vectors from the independent references; ASan/UBSan and libFuzzer runs; the
flash, RAM, stack, heap and soft-float figures. The toolchains come from Debian's packages, which
`make test` installs (tools/system_deps.py): missing on Debian they fail the tests, elsewhere they skip.
"""

from __future__ import annotations


import pytest

from hexgen.toolchain.cross import TARGETS, Target, build_image, parse_run, run_image
from hexgen.toolchain.firmware import FLASH_LIMIT, STACK_LIMIT, prepare, report
from hexgen.toolchain.firmware_markdown import markdown
from hexgen.description import load_robot

from conftest import PAPER, require_system

# every firmware target's toolchain, clang for the fuzzer, valgrind for the host counts
FIRMWARE_PACKAGES = ("gcc-arm-none-eabi", "libnewlib-arm-none-eabi", "qemu-system-arm", "qemu-user",
                     "gcc-aarch64-linux-gnu", "libc6-dev-arm64-cross", "clang", "valgrind")


@pytest.fixture(scope="module")
def fw(tmp_path_factory):
    require_system(*FIRMWARE_PACKAGES)
    robot = load_robot(PAPER)
    folder = tmp_path_factory.mktemp("firmware")
    return robot, folder, report(robot, folder, lambda m: None, fuzz_seconds=8)


@pytest.mark.parametrize("name", list(TARGETS))
def test_every_target_passes_its_vectors(fw, name):
    _, _, result = fw
    t = result["targets"][name]
    assert t["passed"], {k: v for k, v in t["functions"].items() if not v["passed"]}
    assert not t["sanitizer_report"]
    assert len(t["functions"]) >= 13   # every public entry point ran


def test_cortex_m4f_figures(fw):
    _, _, result = fw
    m4 = result["targets"]["cortex-m4f"]
    assert m4["footprint"]["control_step"]["flash"] <= FLASH_LIMIT
    assert m4["stack_measured"]["control_step"] <= STACK_LIMIT
    assert m4["stack_static"]["control_step"]["bytes"] <= STACK_LIMIT
    assert m4["heap_symbols"] == [] and m4["heap_symbols_test_image"] == []
    assert m4["soft_double_calls_test_image"] == []
    model = [v["max_error"] for k, v in m4["functions"].items() if k not in ("fdp", "control_step", "forward_dynamics_loaded") and not k.startswith("mpc")]
    assert max(model) <= 1e-4
    assert m4["functions"]["fdp"]["max_error"] <= 1e-3
    assert 1000 < m4["instructions_per_call"]["control_step"] < 1_000_000
    missed = [r for r in result["figures"] if not r["met"] and not r.get("target")]
    assert not missed, missed


def test_the_mpc_iteration_runs_on_the_cortex_m_targets(fw):
    """hx_mpc_setup + hx_mpc_solve on 10-step tripod horizons in the firmware images, workspace bounded by
    HX_MPC_MAX_BLOCKS to fit the part's RAM: the forces match quadprog on the NumPy condensing (in the vectors),
    the M7's are the host double build's bit for bit, the images link no heap, and the count is a count."""
    _, _, result = fw
    for name in ("cortex-m4f", "cortex-m7"):
        t = result["targets"][name]
        mpc = t["functions"]["mpc"]
        assert mpc["vectors"] == 3 and mpc["passed"], mpc
        assert "HX_MPC_MAX_BLOCKS=30" in t["defines"]
        assert 0 < t["footprint"]["mpc"]["ram"] <= t["footprint"]["all"]["ram"] < t["ram_kib"] * 1024
        assert 100_000 < t["instructions_per_call"]["mpc"] < 50_000_000
        assert t["stack_static"]["mpc"]["bytes"] <= STACK_LIMIT and t["stack_measured"]["mpc"] <= STACK_LIMIT
    assert result["targets"]["cortex-m7"]["functions"]["mpc"]["max_host_diff"] == 0
    assert result["targets"]["cortex-m4f"]["functions"]["mpc"]["max_host_diff"] == 0
    for fn, how in (("mpc", "cold"), ("mpc_warm", "warm-started")):
        row = next(r for r in result["figures"] if r["figure"].startswith(f"Cortex-M7 one {how} MPC iteration"))
        assert row["value"] == result["targets"]["cortex-m7"]["instructions_per_call"][fn]
    for name in ("cortex-m4f", "cortex-m7"):   # the warm start ran from the previous vector's guess, bit for bit
        warm = result["targets"][name]["functions"]["mpc_warm"]
        assert warm["vectors"] == 1 and warm["passed"] and warm["max_host_diff"] == 0, warm


def test_cortex_m7_matches_the_host_double_build(fw):
    _, _, result = fw
    diffs = {k: v["max_host_diff"] for k, v in result["targets"]["cortex-m7"]["functions"].items()}
    assert max(diffs.values()) <= 1e-12
    # the generated kernels use no libm (own sincos): everything but the IK's atan2/acos is bitwise equal
    assert {k for k, d in diffs.items() if d != 0} <= {"ik"}


def test_whole_verify_is_clean_under_asan_and_ubsan(fw):
    _, _, result = fw
    sv = result["sanitized_verify"]
    assert sv["passed"], sv["log_tail"]
    assert " 0 failed" in sv["summary"]


def test_the_sanitizers_do_report_a_planted_overflow(tmp_path):
    """The sanitizer flags and the report detection used above can fail: a read past an array."""
    import re
    import subprocess
    from hexgen.toolchain.firmware import SANITIZE
    src = tmp_path / "oob.c"
    src.write_text("int main(int argc, char **argv) { int a[4] = {0}; (void)argv; return a[argc + 3]; }\n")
    subprocess.run(["cc", *SANITIZE.split(), str(src), "-o", str(tmp_path / "oob")], check=True)
    proc = subprocess.run([str(tmp_path / "oob")], capture_output=True, text=True)
    assert proc.returncode != 0 and re.search(r"(AddressSanitizer|runtime error:)", proc.stderr)


def test_host_instruction_counts(fw):
    _, _, result = fw
    counts = result["host_instructions_per_call"]
    assert counts["fk"] < counts["inverse_dynamics"] < counts["robot_inverse_dynamics"] < counts["control_step"]


def test_aarch64_instruction_counts(fw):
    """Counted by single-stepping qemu-aarch64: 0 and 10 calls, so a wrong count shows as nonsense here."""
    _, _, result = fw
    for name in ("aarch64-double", "aarch64-float"):
        c = result["targets"][name]["instructions_per_call"]
        assert 50 < c["fk"] < c["inverse_dynamics"] < c["robot_inverse_dynamics"] < c["control_step"] < 200_000, c


def test_fuzz_run_is_clean(fw):
    _, _, result = fw
    assert not result["fuzz"]["crashed"], result["fuzz"]["log_tail"]
    assert result["fuzz"]["executions"] > 10_000


def test_markdown_report_lists_every_figure(fw):
    _, _, result = fw
    text = markdown(result)
    for row in result["figures"]:
        assert row["figure"] in text
    assert "## cortex-m4f" in text and "control_step" in text


def test_a_wrong_vector_fails_the_run(fw, tmp_path):
    """The runner can fail: corrupt one expected value and run the vectors natively."""
    robot, folder, _ = fw
    prepared = prepare(robot, tmp_path, lambda m: None)["double"]
    header = prepared["vectors"]
    text = header.read_text()
    start = text.index("hx_vec_ref[")
    first_value = text.index("\n", start) + 3
    end = text.index(",", first_value)
    header.write_text(text[:first_value] + "12345.0" + text[end:])
    host = Target("host", "double", "cc", "", (), False)
    rep = parse_run("host", run_image(host, build_image(host, prepared["generated"], header, tmp_path / "host")))
    assert not rep.passed and "RESULT FAIL" in rep.text
    assert sum(not v["passed"] for v in rep.functions.values()) == 1

"""The runtime's joint sin/cos (hx_rt_sincos in c_runtime/hx_runtime.h) against the C library's.

Every kernel reads its joint angles through hx_rt_sincos, so its error enters every result. Both paths
are swept densely: the direct polynomials (|q| <= HX_TRIG_DIRECT, just past pi) and the reduced path
(Cody-Waite reduction; a block with one far angle sends all of its angles there), in double and in
float, with the project's flags and with the benchmark's (-O3 -march=native -ffp-contract=fast).
The reference is glibc's double sin/cos of the same (float or double) angle.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

from conftest import require_system

import pytest

from hexgen.description import load_robot
from hexgen.emit.generate import generate

ROOT = Path(__file__).resolve().parents[1]

PROGRAM = r"""
#include <math.h>
#include <stdio.h>
#include "hx_runtime.h"

static double worst(const hx_real *q, int n, int force_far, double *out) {
  hx_real in[9], cs[18];
  double w = 0;
  int i;
  for (i = 0; i < n; ++i) in[i] = q[i];
  n += force_far;
  if (force_far) in[n - 1] = (hx_real)10.0;       /* one angle past pi: the block takes the reduced path */
  hx_rt_sincos(in, n, cs);
  for (i = 0; i < n - force_far; ++i) {
    double c = fabs((double)cs[i] - cos((double)in[i])), s = fabs((double)cs[n + i] - sin((double)in[i]));
    w = c > w ? c : w;
    w = s > w ? s : w;
  }
  *out = w > *out ? w : *out;
  return w;
}

int main(void) {
  const long steps = 2000000;
  double direct = 0, reduced = 0, wide = 0;
  hx_real q[8];
  long k;
  int i;
  for (k = 0; k < steps; k += 8) {                 /* [-HX_TRIG_DIRECT, HX_TRIG_DIRECT] */
    for (i = 0; i < 8; ++i) q[i] = (hx_real)(-3.1416 + 6.2832 * (double)(k + i) / (double)(steps - 1));
    worst(q, 8, 0, &direct);
    worst(q, 8, 1, &reduced);
  }
  for (k = 0; k < steps; k += 8) {                 /* far angles, up to the libm hand-over */
    for (i = 0; i < 8; ++i) q[i] = (hx_real)(3.2 + (HX_TRIG_LIMIT - 3.3) * (double)(k + i) / (double)(steps - 1));
    worst(q, 8, 0, &wide);
  }
  printf("%.3e %.3e %.3e\n", direct, reduced, wide);
  return 0;
}
"""

FLAGS = {"project": ["-O2"], "benchmark": ["-O3", "-march=native", "-ffp-contract=fast"]}
# Largest absolute errors measured (2026-12-13, gcc 12, project / benchmark flags): double direct
# 1.1e-15 / 1.0e-15, reduced 2.2e-16 / 1.1e-16, far 2.2e-16 / 1.1e-16; float direct 6.0e-7 / 4.9e-7,
# reduced 9.0e-8 / 7.8e-8, far 9.6e-8 / 8.1e-8. The direct path's error near |q| = pi is the rounding of
# its largest term (q^3/6 ~ 5), a few units in the last place of 1: it is the price of no reduction.
LIMITS = {"double": (2e-15, 5e-16, 5e-16), "float": (1e-6, 2e-7, 2e-7)}


@pytest.fixture(scope="module")
def headers(tmp_path_factory):
    robot = load_robot(ROOT / "configs" / "hexapod_paper.toml")
    out = {}
    for precision in ("double", "float"):
        folder = tmp_path_factory.mktemp(precision)
        (folder / "hexgen.h").write_text(generate(robot, precision=precision).files["hexgen.h"])
        out[precision] = folder
    return out


@pytest.mark.parametrize("flags", sorted(FLAGS))
@pytest.mark.parametrize("precision", ["double", "float"])
def test_sincos_against_libm(headers, tmp_path, precision, flags):
    require_system("gcc")
    src = tmp_path / "trig.c"
    src.write_text(PROGRAM)
    exe = tmp_path / "trig"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", *FLAGS[flags],
                    f"-I{headers[precision]}", f"-I{ROOT / 'c_runtime'}", str(src), "-lm", "-o", str(exe)], check=True)
    direct, reduced, wide = map(float, subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split())
    limit_direct, limit_reduced, limit_wide = LIMITS[precision]
    assert direct <= limit_direct, (precision, flags, direct)
    assert reduced <= limit_reduced, (precision, flags, reduced)
    assert wide <= limit_wide, (precision, flags, wide)

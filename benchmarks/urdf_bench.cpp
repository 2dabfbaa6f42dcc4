// urdf_bench.cpp -- an imported robot's generated C against Pinocchio built from the ORIGINAL URDF.
//
//   urdf_bench STATES.bin PIN_LEG.txt PIN_ROBOT.txt REPEATS
//
// Leg 0 on a fixed body: hexgen's leg ID, M and FD against Pinocchio's RNEA, CRBA and ABA on the URDF
// reduced to that leg (the other legs locked: a one-leg model, so both sides do one leg's work). The
// whole robot: hx_robot_inverse_dynamics against Pinocchio's free-flyer RNEA. The same models' Pinocchio +
// CppADCodeGen C (pinocchio_cg_gen.cpp, world and local conventions, plain and with hexgen's sincos) and
// Pinocchio<casadi::SX>'s CasADi C (pinocchio_casadi_gen.cpp) are linked in and timed as further
// contenders (issue 16). Each side gets its inputs
// in its own form (Pinocchio's base is the root link's origin, hexgen's the CoG), written by
// urdf_speed.py with the expected outputs; every result is checked before anything is timed.
// All jobs are interleaved pass by pass (VM noise falls on every contender alike); one JSON line per
// job with its per-pass mean times, from which urdf_speed.py takes ratios and their ranges.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>

extern "C" {
#include "hexgen.h"
}
#include "generated_contenders.h"

namespace {

constexpr int kDof = HX_LEG_DOF, kJ = HX_NUM_JOINTS, kLegs = HX_NUM_LEGS;
double sink = 0;

double now() { return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Job {
  std::string contender, function;
  int n;
  std::function<double()> check;   // max |result - expected| over the states
  std::function<void()> pass;      // one call on every state: the loop is inside, the call inlined in it
  std::vector<double> passes;      // mean ns per call of each pass
};

template <class Compute, class Error>
Job job(const char *contender, const char *function, int n, Compute compute, Error error) {
  return {contender, function, n,
          [=]() { double m = 0; for (int i = 0; i < n; ++i) { compute(i); m = std::max(m, error(i)); } return m; },
          [=]() { for (int i = 0; i < n; ++i) compute(i); }, {}};
}

double maxdiff(const double *a, const double *b, int n) {
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

std::vector<double> read(std::ifstream &in, size_t n) {
  std::vector<double> v(n);
  in.read(reinterpret_cast<char *>(v.data()), static_cast<std::streamsize>(n * sizeof(double)));
  return v;
}

}  // namespace

int main(int argc, char **argv) {
  if (argc != 5) { std::fprintf(stderr, "usage: %s STATES.bin PIN_LEG.txt PIN_ROBOT.txt REPEATS\n", argv[0]); return 2; }
  pinocchio::Model pleg, prob;
  pleg.loadFromText(argv[2]);
  prob.loadFromText(argv[3]);
  pinocchio::Data dleg(pleg), drob(prob);
  const int repeats = std::atoi(argv[4]);
  std::ifstream in(argv[1], std::ios::binary);
  int32_t header[2];
  in.read(reinterpret_cast<char *>(header), sizeof header);
  const int nleg = header[0], nrob = header[1];
  // leg state: hexgen q qd qdd tau | Pinocchio q v a tau | expected hexgen M id fd | expected Pinocchio M id fd
  const int nq = pleg.nq, nv = pleg.nv, Nq = prob.nq, Nv = prob.nv;
  const size_t leg_size = 4 * kDof + nq + 3 * nv + kDof * kDof + 2 * kDof + nv * nv + 2 * nv;
  const size_t rob_size = 3 * kJ + 9 + Nq + 2 * Nv + kJ + 6 + Nv;
  const std::vector<double> L = read(in, leg_size * nleg), R = read(in, rob_size * nrob);
  if (!in) { std::fprintf(stderr, "short states file\n"); return 2; }
  auto leg = [&](int i) { return L.data() + leg_size * i; };
  auto rob = [&](int i) { return R.data() + rob_size * i; };
  const double g[3] = {0, 0, -9.81}, zero3[3] = {0, 0, 0};
  static double f0[3 * kLegs];
  double out[kJ * kJ + 64], wrench[6];
  using Vec = Eigen::VectorXd;
  auto vec = [](const double *p, int n) { return Eigen::Map<const Vec>(p, n); };
  // offsets inside a leg state
  const int oq = 0, oqd = kDof, oqdd = 2 * kDof, otau = 3 * kDof, opq = 4 * kDof, opv = opq + nq, opa = opv + nv, optau = opa + nv;
  const int oM = optau + nv, oid = oM + kDof * kDof, ofd = oid + kDof, opM = ofd + kDof, opid = opM + nv * nv, opfd = opid + nv;
  std::vector<Job> jobs;
  jobs.push_back(job("hexgen", "leg_inverse_dynamics", nleg,
                  [&](int i) { const double *s = leg(i); hx_leg_inverse_dynamics(0, s + oq, s + oqd, s + oqdd, g, zero3, out); sink += out[0]; },
                  [&](int i) { return maxdiff(out, leg(i) + oid, kDof); }));
  jobs.push_back(job("hexgen", "leg_mass_matrix", nleg,
                  [&](int i) { hx_leg_mass_matrix(0, leg(i) + oq, out); sink += out[0]; },
                  [&](int i) { return maxdiff(out, leg(i) + oM, kDof * kDof); }));
  jobs.push_back(job("hexgen", "leg_forward_dynamics", nleg,
                  [&](int i) { const double *s = leg(i); hx_leg_forward_dynamics(0, s + oq, s + oqd, s + otau, g, zero3, out); sink += out[0]; },
                  [&](int i) { return maxdiff(out, leg(i) + ofd, kDof); }));
  jobs.push_back(job("hexgen", "robot_inverse_dynamics", nrob,
                  [&](int i) { const double *s = rob(i);
                               hx_robot_inverse_dynamics(s, s + kJ, s + 2 * kJ, f0, g, s + 3 * kJ, s + 3 * kJ + 3, s + 3 * kJ + 6, out, wrench); sink += out[0]; },
                  [&](int i) { const double *e = rob(i) + 3 * kJ + 9 + Nq + 2 * Nv; return std::max(maxdiff(out, e, kJ), maxdiff(wrench, e + kJ, 6)); }));
  jobs.push_back(job("pinocchio", "leg_inverse_dynamics", nleg,
                  [&](int i) { const double *s = leg(i); pinocchio::rnea(pleg, dleg, vec(s + opq, nq), vec(s + opv, nv), vec(s + opa, nv)); sink += dleg.tau[0]; },
                  [&](int i) { return maxdiff(dleg.tau.data(), leg(i) + opid, nv); }));
  jobs.push_back(job("pinocchio", "leg_mass_matrix", nleg,
                  [&](int i) { pinocchio::crba(pleg, dleg, vec(leg(i) + opq, nq)); sink += dleg.M(0, 0); },
                  [&](int i) { double m = 0;   // crba fills the upper triangle
                               for (int r = 0; r < nv; ++r) for (int c = r; c < nv; ++c) m = std::max(m, std::fabs(dleg.M(r, c) - leg(i)[opM + r * nv + c]));
                               return m; }));
  jobs.push_back(job("pinocchio", "leg_forward_dynamics", nleg,
                  [&](int i) { const double *s = leg(i); pinocchio::aba(pleg, dleg, vec(s + opq, nq), vec(s + opv, nv), vec(s + optau, nv)); sink += dleg.ddq[0]; },
                  [&](int i) { return maxdiff(dleg.ddq.data(), leg(i) + opfd, nv); }));
  jobs.push_back(job("pinocchio", "robot_inverse_dynamics", nrob,
                  [&](int i) { const double *s = rob(i) + 3 * kJ + 9; pinocchio::rnea(prob, drob, vec(s, Nq), vec(s + Nq, Nv), vec(s + Nq + Nv, Nv)); sink += drob.tau[0]; },
                  [&](int i) { return maxdiff(drob.tau.data(), rob(i) + 3 * kJ + 9 + Nq + 2 * Nv + kJ + 6, Nv); }));
  // Pinocchio-CG: x = [q, v, a] is contiguous in a state (rnea); aba takes [q, v, tau], copied here
  std::vector<double> xfd(static_cast<size_t>(nleg) * 3 * nv);
  for (int i = 0; i < nleg; ++i) {
    const double *s = leg(i);
    std::copy(s + opq, s + opq + 2 * nv, &xfd[static_cast<size_t>(i) * 3 * nv]);
    std::copy(s + optau, s + optau + nv, &xfd[static_cast<size_t>(i) * 3 * nv + 2 * nv]);
  }
  using generated_contenders::Kernel;
  for (const generated_contenders::Variant &var : generated_contenders::kVariants) {
    const Kernel id = var.id, m = var.m, fd = var.fd, rk = var.robot;
    if (nq != nv) break;   // a leg with a continuous joint: the leg functions' x layout above does not hold
    if (id)
      jobs.push_back(job(var.name, "leg_inverse_dynamics", nleg, [&, id](int i) { id(leg(i) + opq, out); sink += out[0]; },
                         [&](int i) { return maxdiff(out, leg(i) + opid, nv); }));
    jobs.push_back(job(var.name, "leg_mass_matrix", nleg, [&, m](int i) { m(leg(i) + opq, out); sink += out[0]; },
                       [&](int i) { return maxdiff(out, leg(i) + opM, nv * nv); }));
    jobs.push_back(job(var.name, "leg_forward_dynamics", nleg,
                       [&, fd](int i) { fd(&xfd[static_cast<size_t>(i) * 3 * nv], out); sink += out[0]; },
                       [&](int i) { return maxdiff(out, leg(i) + opfd, nv); }));
    if (rk)
      jobs.push_back(job(var.name, "robot_inverse_dynamics", nrob, [&, rk](int i) { rk(rob(i) + 3 * kJ + 9, out); sink += out[0]; },
                         [&](int i) { return maxdiff(out, rob(i) + 3 * kJ + 9 + Nq + 2 * Nv + kJ + 6, Nv); }));
  }
  for (auto &j : jobs) {
    const double worst = j.check();
    std::fprintf(stderr, "%s %s: max abs error %.2e over %d states\n", j.contender.c_str(), j.function.c_str(), worst, j.n);
    if (!(worst < 1e-6)) { std::fprintf(stderr, "check failed: not timing wrong results\n"); return 3; }
  }
  for (int r = 0; r < repeats + 3; ++r)
    for (auto &j : jobs) {
      const double a = now();
      j.pass();
      if (r >= 3) j.passes.push_back((now() - a) / j.n);   // three warm-up passes
    }
  for (const auto &j : jobs) {
    std::printf("{\"contender\": \"%s\", \"function\": \"%s\", \"passes_ns\": [", j.contender.c_str(), j.function.c_str());
    for (size_t k = 0; k < j.passes.size(); ++k) std::printf("%s%.3f", k ? ", " : "", j.passes[k]);
    std::printf("]}\n");
  }
  std::fprintf(stderr, "sink %g\n", sink);
  return 0;
}

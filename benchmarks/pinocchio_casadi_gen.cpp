// pinocchio_casadi_gen.cpp -- Pinocchio templated on CasADi's SX, the second generated-code contender of
// issue 16.
//
//   pinocchio_casadi_gen PIN_LEG.txt PIN_ROBOT.txt OUT_DIR
//
// Runs Pinocchio's algorithms on casadi::SX scalars (pinocchio/autodiff/casadi.hpp) and saves each result
// as a serialized casadi::Function OUT_DIR/pcas_NAME.casadi; benchmarks/pinocchio_casadi.py then writes
// CasADi's own C for them (CodeGenerator, what a Pinocchio + CasADi user ships). Same functions and
// argument layouts as pinocchio_cg_gen.cpp:
//   pcas_leg_rnea                x = [q, v, a]          y = tau                (leg on a fixed base)
//   pcas_leg_crba_world/local    x = q                  y = M, row-major, both triangles
//   pcas_leg_aba_world/local     x = [q, v, tau]        y = ddq
//   pcas_robot_rnea              x = [q (7 + N), v (6 + N), a (6 + N)]   y = tau (6 + N; free-flyer root)
#include <pinocchio/autodiff/casadi.hpp>  // first: the SX scalar's traits before the algorithms

#include <cstdio>
#include <functional>
#include <string>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>

using SX = casadi::SX;
using SXModel = pinocchio::ModelTpl<SX>;
using SXData = pinocchio::DataTpl<SX>;
using SXVector = Eigen::Matrix<SX, Eigen::Dynamic, 1>;

// y = f(x) on symbols, saved as OUT_DIR/NAME.casadi.
void save_function(const std::string &dir, const std::string &name, int nx, const std::function<SXVector(const SXVector &)> &f) {
  SX xs = SX::sym("x", nx);
  SXVector x(nx);
  for (int i = 0; i < nx; ++i) x[i] = xs(i);
  SXVector y = f(x);
  SX ys = SX::zeros(y.size());
  for (int i = 0; i < (int)y.size(); ++i) ys(i) = y[i];
  casadi::Function(name, {xs}, {ys}).save(dir + "/" + name + ".casadi");
}

int main(int argc, char **argv) {
  if (argc != 4) { std::fprintf(stderr, "usage: %s PIN_LEG.txt PIN_ROBOT.txt OUT_DIR\n", argv[0]); return 2; }
  pinocchio::Model leg, robot;
  leg.loadFromText(argv[1]);
  robot.loadFromText(argv[2]);
  SXModel al = leg.cast<SX>(), ar = robot.cast<SX>();
  SXData dl(al), dr(ar);
  const std::string dir = argv[3];
  const int n = (int)leg.nv, nq = (int)robot.nq, nv = (int)robot.nv;
  save_function(dir, "pcas_leg_rnea", 3 * n, [&](const SXVector &x) {
    pinocchio::rnea(al, dl, x.segment(0, n), x.segment(n, n), x.segment(2 * n, n));
    return SXVector(dl.tau);
  });
  for (auto conv : {pinocchio::Convention::WORLD, pinocchio::Convention::LOCAL}) {
    const std::string tag = conv == pinocchio::Convention::WORLD ? "world" : "local";
    save_function(dir, "pcas_leg_crba_" + tag, n, [&](const SXVector &x) {
      pinocchio::crba(al, dl, x, conv);
      SXVector y(n * n);
      for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) y[r * n + c] = r <= c ? dl.M(r, c) : dl.M(c, r);  // crba fills the upper triangle
      return y;
    });
    save_function(dir, "pcas_leg_aba_" + tag, 3 * n, [&](const SXVector &x) {
      pinocchio::aba(al, dl, x.segment(0, n), x.segment(n, n), x.segment(2 * n, n), conv);
      return SXVector(dl.ddq);
    });
  }
  save_function(dir, "pcas_robot_rnea", nq + 2 * nv, [&](const SXVector &x) {
    pinocchio::rnea(ar, dr, x.segment(0, nq), x.segment(nq, nv), x.segment(nq + nv, nv));
    return SXVector(dr.tau);
  });
  return 0;
}

// pinocchio_cg_gen.cpp -- Pinocchio's own code generation (CppADCodeGen), the contender of issue 16.
//
//   pinocchio_cg_gen PIN_LEG.txt PIN_ROBOT.txt OUT.c
//
// Records Pinocchio's algorithms on CppAD::AD<CppAD::cg::CG<double>> scalars (what
// pinocchio/codegen/cppadcg.hpp provides and its CodeGenRNEA / CodeGenCRBA / CodeGenABA classes do) and
// writes the forward-zero code CppADCodeGen's C language backend emits, one plain C function per
// algorithm, `void NAME(const double *x, double *y)`, so that the benchmark compiles it with the same
// flags as hexgen's C and calls it directly (CodeGenBase would compile its own shared library with
// -Ofast and call it through a function table):
//   pcg_leg_rnea           x = [q, v, a]          y = tau                (leg on a fixed base)
//   pcg_leg_crba_world/local  x = q               y = M, row-major, both triangles
//   pcg_leg_aba_world/local   x = [q, v, tau]     y = ddq
//   pcg_robot_rnea         x = [q (7 + N), v (6 + N), a (6 + N)]   y = tau (6 + N; free-flyer root)
// The models' gravity is part of the recorded constants (it is an input of hexgen's kernels).
#include <pinocchio/codegen/cppadcg.hpp>  // first: the AD scalar's traits before the algorithms

#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>

using CGD = CppAD::cg::CG<double>;
using ADCG = CppAD::AD<CGD>;
using ADModel = pinocchio::ModelTpl<ADCG>;
using ADData = pinocchio::DataTpl<ADCG>;
using ADVector = Eigen::Matrix<ADCG, Eigen::Dynamic, 1>;

// y = f(x) recorded once, then CppADCodeGen's C for its value: the body of `void name(x, y)`.
std::string c_function(const std::string &name, int nx, const std::function<ADVector(const ADVector &)> &f) {
  ADVector x(nx);
  for (int i = 0; i < nx; ++i) x[i] = 0.1;
  CppAD::Independent(x);
  ADVector y = f(x);
  CppAD::ADFun<CGD> fun(x, y);
  fun.optimize();
  CppAD::cg::CodeHandler<double> handler;
  std::vector<CGD> ind(nx);
  handler.makeVariables(ind);
  std::vector<CGD> dep = fun.Forward(0, ind);
  CppAD::cg::LanguageC<double> lang("double");
  CppAD::cg::LangCDefaultVariableNameGenerator<double> names("y", "x", "v", "array");
  std::ostringstream body;
  handler.generateCode(body, lang, dep, names);
  std::ostringstream out;
  const size_t temps = names.getMaxTemporaryVariableID() + 1;
  out << "void " << name << "(const double *x, double *y) {\n  double v[" << temps << "];\n  (void)v;\n"
      << body.str() << "}\n\n";
  return out.str();
}

int main(int argc, char **argv) {
  if (argc != 4) { std::fprintf(stderr, "usage: %s PIN_LEG.txt PIN_ROBOT.txt OUT.c\n", argv[0]); return 2; }
  pinocchio::Model leg, robot;
  leg.loadFromText(argv[1]);
  robot.loadFromText(argv[2]);
  ADModel al = leg.cast<ADCG>(), ar = robot.cast<ADCG>();
  ADData dl(al), dr(ar);
  const int n = (int)leg.nv, nq = (int)robot.nq, nv = (int)robot.nv;
  std::ostringstream file;
  file << "/* Pinocchio + CppADCodeGen forward-zero code, written by benchmarks/pinocchio_cg_gen.cpp. */\n"
       << "#include <math.h>\n\n";
  file << c_function("pcg_leg_rnea", 3 * n, [&](const ADVector &x) {
    pinocchio::rnea(al, dl, x.segment(0, n), x.segment(n, n), x.segment(2 * n, n));
    return ADVector(dl.tau);
  });
  for (auto conv : {pinocchio::Convention::WORLD, pinocchio::Convention::LOCAL}) {
    const std::string tag = conv == pinocchio::Convention::WORLD ? "world" : "local";
    file << c_function("pcg_leg_crba_" + tag, n, [&](const ADVector &x) {
      pinocchio::crba(al, dl, x, conv);
      ADVector y(n * n);
      for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) y[r * n + c] = r <= c ? dl.M(r, c) : dl.M(c, r);  // crba fills the upper triangle
      return y;
    });
    file << c_function("pcg_leg_aba_" + tag, 3 * n, [&](const ADVector &x) {
      pinocchio::aba(al, dl, x.segment(0, n), x.segment(n, n), x.segment(2 * n, n), conv);
      return ADVector(dl.ddq);
    });
  }
  file << c_function("pcg_robot_rnea", nq + 2 * nv, [&](const ADVector &x) {
    pinocchio::rnea(ar, dr, x.segment(0, nq), x.segment(nq, nv), x.segment(nq + nv, nv));
    return ADVector(dr.tau);
  });
  std::ofstream(argv[3]) << file.str();
  return 0;
}

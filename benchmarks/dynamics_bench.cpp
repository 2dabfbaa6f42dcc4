// dynamics_bench.cpp -- the generated dynamics against Pinocchio and MuJoCo, in one process.
//
//   dynamics_bench STATES.bin PIN_LEG.txt PIN_ROBOT.txt LEG.xml ROBOT.xml REPEATS FOOT
// (FOOT: leg 0's foot frame in the URDF export and site in the MJCF export, e.g. front_left_foot)
//
// Every contender computes the same quantity on the same states (leg 0 of the default robot on a
// fixed body; the whole robot on a free-floating platform with identity orientation and zero linear
// velocity, foot forces zero). Before timing, each result is compared with the NumPy reference
// written into STATES.bin by dynamics_bench.py. Every call is timed on its own with steady_clock;
// the median cost of an empty timed region is subtracted and reported. One JSON line per record.
//
// All contenders are interleaved: each repeat times one pass over the states of every (contender,
// function) in turn, so that a burst of noise from the VM (which lasts seconds) falls on all of them
// alike instead of on whichever contender happened to be running; a warm-up runs every job first.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <pinocchio/serialization.hpp>

extern "C" {
#include "hexgen.h"
}
#include "generated_contenders.h"

namespace {

constexpr int kDof = HX_LEG_DOF, kLegs = HX_NUM_LEGS, kJ = HX_NUM_JOINTS;

struct LegState {   // inputs, then the NumPy reference outputs
  double q[kDof], qd[kDof], qdd[kDof], tau[kDof];
  double p[3], J[3 * kDof], M[kDof * kDof], h[kDof], id[kDof], fd[kDof];
  double f[3], id_loaded[kDof];   // a foot force (body frame, N) and the inverse dynamics under it
};
struct RobotState {
  double q[kJ], qd[kJ], qdd[kJ], omega[3], domega[3], accel[3];
  double tau[kJ], wrench[6];
  double model[kLegs * (3 + 3 * kDof + 3 + kDof * kDof + kDof)];  // hx_leg_model_t of every leg
};

std::vector<double> g_sink(64);
double now() { return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Median cost of an empty timed region. Measured again right before every timed pass (the VM's clock
// cost drifts by several ns between seconds, which is a quarter of a leg M call).
double timer_overhead(int samples = 2000) {
  std::vector<double> t(samples);
  for (auto &x : t) { double a = now(); x = now() - a; }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

// One (contender, function) to time. The timed loops are members of the template below, so the call
// being timed is the contender's own code, with no indirection inside the timed region.
struct Job {
  std::string contender, function;
  int n = 0;
  double max_err = 0;
  std::vector<double> times, passes;  // per-call times (ns, overhead subtracted); mean per call of each pass
  virtual ~Job() = default;
  virtual void check() = 0;                  // compare every state's result with the reference
  virtual void timed_pass(double overhead) = 0;
  virtual void loop_pass() = 0;              // back to back, no per-call timer (throughput)
};

template <class Compute, class Check>
struct JobOf : Job {
  Compute compute;
  Check check_one;
  JobOf(Compute c, Check k) : compute(c), check_one(k) {}
  void check() override {
    for (int i = 0; i < n; ++i) { compute(i); max_err = std::max(max_err, check_one(i)); }
  }
  void timed_pass(double overhead) override {
    for (int i = 0; i < n; ++i) {
      double a = now();
      compute(i);
      double b = now();
      times.push_back(std::max(0.0, b - a - overhead));
    }
  }
  void loop_pass() override {
    double a = now();
    for (int i = 0; i < n; ++i) compute(i);
    passes.push_back((now() - a) / n);
  }
};

template <class Compute, class Check>
std::unique_ptr<Job> run(const std::string &contender, const std::string &function, int n, Compute compute, Check check) {
  auto job = std::make_unique<JobOf<Compute, Check>>(compute, check);
  job->contender = contender;
  job->function = function;
  job->n = n;
  return job;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[(size_t)(p * (v.size() - 1))];
}

double maxdiff(const double *a, const double *b, int n) {
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

}  // namespace

int main(int argc, char **argv) {
  if (argc != 8) { std::fprintf(stderr, "usage: %s STATES PIN_LEG PIN_ROBOT LEG.xml ROBOT.xml REPEATS FOOT\n", argv[0]); return 2; }
  const char *foot_name = argv[7];
  const int repeats = std::atoi(argv[6]);
  std::ifstream in(argv[1], std::ios::binary);
  int32_t nleg = 0, nrob = 0;
  in.read((char *)&nleg, 4);
  in.read((char *)&nrob, 4);
  std::vector<LegState> legs(nleg);
  std::vector<RobotState> robots(nrob);
  in.read((char *)legs.data(), sizeof(LegState) * nleg);
  in.read((char *)robots.data(), sizeof(RobotState) * nrob);
  int32_t perm[kJ];  // our joint k is Pinocchio's velocity index 6 + perm[k] (it orders URDF branches its own way)
  in.read((char *)perm, sizeof perm);
  if (!in) { std::fprintf(stderr, "short states file\n"); return 2; }
  const double g[3] = {0, 0, -9.81}, zero3[3] = {0, 0, 0};
  std::vector<std::unique_ptr<Job>> out;
  double buf[256], buf2[64];

  // ---- hexgen (leg 0, body frame) ----
  out.push_back(run("hexgen", "leg_fk", nleg, [&](int i) { hx_leg_fk(0, legs[i].q, buf); g_sink[0] += buf[0]; },
                    [&](int i) { hx_leg_fk(0, legs[i].q, buf); return maxdiff(buf, legs[i].p, 3); }));
  out.push_back(run("hexgen", "leg_jacobian", nleg, [&](int i) { hx_leg_jacobian(0, legs[i].q, buf); g_sink[0] += buf[0]; },
                    [&](int i) { hx_leg_jacobian(0, legs[i].q, buf); return maxdiff(buf, legs[i].J, 3 * kDof); }));
  out.push_back(run("hexgen", "leg_mass_matrix", nleg, [&](int i) { hx_leg_mass_matrix(0, legs[i].q, buf); g_sink[0] += buf[0]; },
                    [&](int i) { hx_leg_mass_matrix(0, legs[i].q, buf); return maxdiff(buf, legs[i].M, kDof * kDof); }));
  out.push_back(run("hexgen", "leg_bias", nleg, [&](int i) { hx_leg_bias(0, legs[i].q, legs[i].qd, g, buf); g_sink[0] += buf[0]; },
                    [&](int i) { hx_leg_bias(0, legs[i].q, legs[i].qd, g, buf); return maxdiff(buf, legs[i].h, kDof); }));
  out.push_back(run("hexgen", "leg_inverse_dynamics", nleg,
                    [&](int i) { hx_leg_inverse_dynamics(0, legs[i].q, legs[i].qd, legs[i].qdd, g, zero3, buf); g_sink[0] += buf[0]; },
                    [&](int i) { hx_leg_inverse_dynamics(0, legs[i].q, legs[i].qd, legs[i].qdd, g, zero3, buf); return maxdiff(buf, legs[i].id, kDof); }));
  out.push_back(run("hexgen", "leg_inverse_dynamics_loaded", nleg,
                    [&](int i) { hx_leg_inverse_dynamics(0, legs[i].q, legs[i].qd, legs[i].qdd, g, legs[i].f, buf); g_sink[0] += buf[0]; },
                    [&](int i) { hx_leg_inverse_dynamics(0, legs[i].q, legs[i].qd, legs[i].qdd, g, legs[i].f, buf); return maxdiff(buf, legs[i].id_loaded, kDof); }));
  out.push_back(run("hexgen", "leg_forward_dynamics", nleg,
                    [&](int i) { hx_leg_forward_dynamics(0, legs[i].q, legs[i].qd, legs[i].tau, g, zero3, buf); g_sink[0] += buf[0]; },
                    [&](int i) { hx_leg_forward_dynamics(0, legs[i].q, legs[i].qd, legs[i].tau, g, zero3, buf); return maxdiff(buf, legs[i].fd, kDof); }));
  out.push_back(run("hexgen", "leg_ik", nleg, [&](int i) { hx_leg_ik(0, legs[i].p, buf); g_sink[0] += buf[0]; },
                    [&](int i) { hx_leg_ik(0, legs[i].p, buf); hx_leg_fk(0, buf, buf2); return maxdiff(buf2, legs[i].p, 3); }));
  static double f0[3 * kLegs] = {0};
  out.push_back(run("hexgen", "robot_inverse_dynamics", nrob,
                    [&](int i) { const RobotState &s = robots[i]; hx_robot_inverse_dynamics(s.q, s.qd, s.qdd, f0, g, s.omega, s.domega, s.accel, buf, buf2); g_sink[0] += buf[0]; },
                    [&](int i) { const RobotState &s = robots[i]; hx_robot_inverse_dynamics(s.q, s.qd, s.qdd, f0, g, s.omega, s.domega, s.accel, buf, buf2);
                                 return std::max(maxdiff(buf, s.tau, kJ), maxdiff(buf2, s.wrench, 6)); }));
  static hx_leg_model_t mo[kLegs];
  out.push_back(run("hexgen", "robot_model_fused", nrob,
                    [&](int i) { hx_robot_model(robots[i].q, robots[i].qd, g, mo); g_sink[0] += mo[0].M[0]; },
                    [&](int i) { hx_robot_model(robots[i].q, robots[i].qd, g, mo);
                                 return maxdiff(reinterpret_cast<const double *>(mo), robots[i].model, (int)(sizeof mo / sizeof(double))); }));
  // what hx_control_step uses: p, J, Jdot qd of every leg, the leading part of each leg's model record
  static hx_leg_kinematics_t ki[kLegs];
  auto kinematics_error = [&](int i) {
    const int per = (int)(sizeof(hx_leg_model_t) / sizeof(double)), k = (int)(sizeof(hx_leg_kinematics_t) / sizeof(double));
    double e = 0;
    for (int leg = 0; leg < kLegs; ++leg)
      e = std::max(e, maxdiff(reinterpret_cast<const double *>(&ki[leg]), robots[i].model + leg * per, k));
    return e;
  };
  out.push_back(run("hexgen", "robot_kinematics_fused", nrob,
                    [&](int i) { hx_robot_kinematics(robots[i].q, robots[i].qd, ki); g_sink[0] += ki[0].J[0]; },
                    [&](int i) { hx_robot_kinematics(robots[i].q, robots[i].qd, ki); return kinematics_error(i); }));
  // every leg's fixed-body inverse dynamics under a foot force: one call (the legs as lanes when they
  // share a model) against six calls of the one-leg function, whose torques it must reproduce
  double feet_f[3 * kLegs], tau_all[kJ], tau_loop[kJ];
  for (int j = 0; j < kLegs; ++j) { feet_f[3 * j] = 1.0 + j; feet_f[3 * j + 1] = -2.0 + 0.5 * j; feet_f[3 * j + 2] = 20.0 - j; }
  const double g_down[3] = {0, 0, -9.81};
  auto legs_loop = [&](int i) {
    for (int j = 0; j < kLegs; ++j)
      hx_leg_inverse_dynamics(j, robots[i].q + j * kDof, robots[i].qd + j * kDof, robots[i].qdd + j * kDof, g_down,
                              feet_f + 3 * j, tau_loop + j * kDof);
  };
  out.push_back(run("hexgen", "legs_inverse_dynamics", nrob,
                    [&](int i) { hx_legs_inverse_dynamics(robots[i].q, robots[i].qd, robots[i].qdd, g_down, feet_f, tau_all); g_sink[0] += tau_all[0]; },
                    [&](int i) { hx_legs_inverse_dynamics(robots[i].q, robots[i].qd, robots[i].qdd, g_down, feet_f, tau_all);
                                 legs_loop(i); return maxdiff(tau_all, tau_loop, kJ); }));
  out.push_back(run("hexgen_leg_by_leg", "legs_inverse_dynamics", nrob, [&](int i) { legs_loop(i); g_sink[0] += tau_loop[0]; },
                    [&](int i) { legs_loop(i); hx_legs_inverse_dynamics(robots[i].q, robots[i].qd, robots[i].qdd, g_down, feet_f, tau_all);
                                 return maxdiff(tau_all, tau_loop, kJ); }));

  // ---- Pinocchio ----
  pinocchio::Model pleg, prob;
  pleg.loadFromText(argv[2]);
  prob.loadFromText(argv[3]);
  pinocchio::Data dleg(pleg), drob(prob);
  const auto foot = pleg.getFrameId(foot_name);
  using Vec = Eigen::VectorXd;
  auto vec = [](const double *p, int n) { return Eigen::Map<const Vec>(p, n); };
  Vec v0 = Vec::Zero(kDof);
  pinocchio::Data::Matrix6x Jf = pinocchio::Data::Matrix6x::Zero(6, kDof);
  out.push_back(run("pinocchio", "leg_fk", nleg,
                    [&](int i) { pinocchio::framesForwardKinematics(pleg, dleg, vec(legs[i].q, kDof)); g_sink[0] += dleg.oMf[foot].translation()[0]; },
                    [&](int i) { pinocchio::framesForwardKinematics(pleg, dleg, vec(legs[i].q, kDof)); return maxdiff(dleg.oMf[foot].translation().data(), legs[i].p, 3); }));
  out.push_back(run("pinocchio", "leg_jacobian", nleg,
                    [&](int i) { pinocchio::computeFrameJacobian(pleg, dleg, vec(legs[i].q, kDof), foot, pinocchio::LOCAL_WORLD_ALIGNED, Jf); g_sink[0] += Jf(0, 0); },
                    [&](int i) { pinocchio::computeFrameJacobian(pleg, dleg, vec(legs[i].q, kDof), foot, pinocchio::LOCAL_WORLD_ALIGNED, Jf);
                                 double m = 0; for (int r = 0; r < 3; ++r) for (int c = 0; c < kDof; ++c) m = std::max(m, std::fabs(Jf(r, c) - legs[i].J[r * kDof + c])); return m; }));
  out.push_back(run("pinocchio", "leg_mass_matrix", nleg,
                    [&](int i) { pinocchio::crba(pleg, dleg, vec(legs[i].q, kDof)); g_sink[0] += dleg.M(0, 0); },
                    [&](int i) { pinocchio::crba(pleg, dleg, vec(legs[i].q, kDof)); dleg.M.triangularView<Eigen::StrictlyLower>() = dleg.M.transpose().triangularView<Eigen::StrictlyLower>();
                                 double m = 0; for (int r = 0; r < kDof; ++r) for (int c = 0; c < kDof; ++c) m = std::max(m, std::fabs(dleg.M(r, c) - legs[i].M[r * kDof + c])); return m; }));
  out.push_back(run("pinocchio", "leg_bias", nleg,
                    [&](int i) { pinocchio::nonLinearEffects(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof)); g_sink[0] += dleg.nle[0]; },
                    [&](int i) { pinocchio::nonLinearEffects(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof)); return maxdiff(dleg.nle.data(), legs[i].h, kDof); }));
  out.push_back(run("pinocchio", "leg_inverse_dynamics", nleg,
                    [&](int i) { pinocchio::rnea(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].qdd, kDof)); g_sink[0] += dleg.tau[0]; },
                    [&](int i) { pinocchio::rnea(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].qdd, kDof)); return maxdiff(dleg.tau.data(), legs[i].id, kDof); }));
  // the foot force as Pinocchio's external force on the last joint (its frame, about its origin), made
  // before timing: the timed call is rnea with fext, as a user with the force already in that form
  const auto last = pleg.frames[foot].parentJoint;
  std::vector<pinocchio::container::aligned_vector<pinocchio::Force>> fext(nleg);
  for (int i = 0; i < nleg; ++i) {
    pinocchio::forwardKinematics(pleg, dleg, vec(legs[i].q, kDof));
    const Eigen::Vector3d f = Eigen::Map<const Eigen::Vector3d>(legs[i].f), p = Eigen::Map<const Eigen::Vector3d>(legs[i].p);
    fext[i].assign(pleg.njoints, pinocchio::Force::Zero());
    fext[i][last] = dleg.oMi[last].actInv(pinocchio::Force(f, p.cross(f)));
  }
  out.push_back(run("pinocchio", "leg_inverse_dynamics_loaded", nleg,
                    [&](int i) { pinocchio::rnea(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].qdd, kDof), fext[i]); g_sink[0] += dleg.tau[0]; },
                    [&](int i) { pinocchio::rnea(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].qdd, kDof), fext[i]); return maxdiff(dleg.tau.data(), legs[i].id_loaded, kDof); }));
  out.push_back(run("pinocchio", "leg_forward_dynamics", nleg,
                    [&](int i) { pinocchio::aba(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].tau, kDof)); g_sink[0] += dleg.ddq[0]; },
                    [&](int i) { pinocchio::aba(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].tau, kDof)); return maxdiff(dleg.ddq.data(), legs[i].fd, kDof); }));
  // the derivatives (issue 27): hexgen's generated kernels and Pinocchio's analytical ones, unloaded foot,
  // each checked against the other (they share no code) before timing
  static double d1[kDof * kDof], d2[kDof * kDof], d3[kDof * kDof];
  pinocchio::Data dchk(pleg);
  auto vs_pin_rnea = [&](int i) {
    pinocchio::computeRNEADerivatives(pleg, dchk, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].qdd, kDof));
    double m = 0;
    for (int r = 0; r < kDof; ++r)
      for (int c = 0; c < kDof; ++c)
        m = std::max({m, std::fabs(d1[r * kDof + c] - dchk.dtau_dq(r, c)), std::fabs(d2[r * kDof + c] - dchk.dtau_dv(r, c))});
    return m;
  };
  auto vs_pin_aba = [&](int i) {
    pinocchio::computeABADerivatives(pleg, dchk, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].tau, kDof));
    dchk.Minv.triangularView<Eigen::StrictlyLower>() = dchk.Minv.transpose().triangularView<Eigen::StrictlyLower>();
    double m = 0;
    for (int r = 0; r < kDof; ++r)
      for (int c = 0; c < kDof; ++c)
        m = std::max({m, std::fabs(d1[r * kDof + c] - dchk.ddq_dq(r, c)), std::fabs(d2[r * kDof + c] - dchk.ddq_dv(r, c)),
                      std::fabs(d3[r * kDof + c] - dchk.Minv(r, c))});
    return m;
  };
  out.push_back(run("hexgen", "leg_inverse_dynamics_derivatives", nleg,
                    [&](int i) { hx_leg_inverse_dynamics_derivatives(0, legs[i].q, legs[i].qd, legs[i].qdd, g, zero3, d1, d2, d3); g_sink[0] += d1[0]; },
                    [&](int i) { hx_leg_inverse_dynamics_derivatives(0, legs[i].q, legs[i].qd, legs[i].qdd, g, zero3, d1, d2, d3); return vs_pin_rnea(i); }));
  out.push_back(run("pinocchio", "leg_inverse_dynamics_derivatives", nleg,
                    [&](int i) { pinocchio::computeRNEADerivatives(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].qdd, kDof)); g_sink[0] += dleg.dtau_dq(0, 0); },
                    [&](int i) { hx_leg_inverse_dynamics_derivatives(0, legs[i].q, legs[i].qd, legs[i].qdd, g, zero3, d1, d2, d3); return vs_pin_rnea(i); }));
  out.push_back(run("hexgen", "leg_forward_dynamics_derivatives", nleg,
                    [&](int i) { hx_leg_forward_dynamics_derivatives(0, legs[i].q, legs[i].qd, legs[i].tau, g, zero3, d1, d2, d3); g_sink[0] += d1[0]; },
                    [&](int i) { hx_leg_forward_dynamics_derivatives(0, legs[i].q, legs[i].qd, legs[i].tau, g, zero3, d1, d2, d3); return vs_pin_aba(i); }));
  out.push_back(run("pinocchio", "leg_forward_dynamics_derivatives", nleg,
                    [&](int i) { pinocchio::computeABADerivatives(pleg, dleg, vec(legs[i].q, kDof), vec(legs[i].qd, kDof), vec(legs[i].tau, kDof)); g_sink[0] += dleg.ddq_dq(0, 0); },
                    [&](int i) { hx_leg_forward_dynamics_derivatives(0, legs[i].q, legs[i].qd, legs[i].tau, g, zero3, d1, d2, d3); return vs_pin_aba(i); }));
  Vec q(prob.nq), v(prob.nv), a(prob.nv);
  auto fill = [&](const RobotState &s) {
    q.setZero();
    q[6] = 1.0;  // identity orientation (x, y, z, w)
    for (int k = 0; k < kJ; ++k) { q[7 + perm[k]] = s.q[k]; v[6 + perm[k]] = s.qd[k]; a[6 + perm[k]] = s.qdd[k]; }
    for (int k = 0; k < 3; ++k) { v[k] = 0; v[3 + k] = s.omega[k]; a[k] = s.accel[k]; a[3 + k] = s.domega[k]; }
  };
  out.push_back(run("pinocchio", "robot_inverse_dynamics", nrob,
                    [&](int i) { fill(robots[i]); pinocchio::rnea(prob, drob, q, v, a); g_sink[0] += drob.tau[0]; },
                    [&](int i) { fill(robots[i]); pinocchio::rnea(prob, drob, q, v, a);
                                 double m = maxdiff(drob.tau.data(), robots[i].wrench, 6);
                                 for (int k = 0; k < kJ; ++k) m = std::max(m, std::fabs(drob.tau[6 + perm[k]] - robots[i].tau[k]));
                                 return m; }));

  // ---- Pinocchio's generated code (CppADCodeGen; CasADi): inputs laid out before timing, as a user would hold them ----
  std::vector<double> xid(nleg * 3 * kDof), xfd(nleg * 3 * kDof);
  for (int i = 0; i < nleg; ++i)
    for (int k = 0; k < kDof; ++k) {
      double *a = &xid[i * 3 * kDof], *b = &xfd[i * 3 * kDof];
      a[k] = b[k] = legs[i].q[k];
      a[kDof + k] = b[kDof + k] = legs[i].qd[k];
      a[2 * kDof + k] = legs[i].qdd[k];
      b[2 * kDof + k] = legs[i].tau[k];
    }
  const int rx = (int)(prob.nq + 2 * prob.nv);
  std::vector<double> xr(nrob * rx);
  for (int i = 0; i < nrob; ++i) {
    fill(robots[i]);
    std::copy(q.data(), q.data() + prob.nq, &xr[i * rx]);
    std::copy(v.data(), v.data() + prob.nv, &xr[i * rx + prob.nq]);
    std::copy(a.data(), a.data() + prob.nv, &xr[i * rx + prob.nq + prob.nv]);
  }
  using generated_contenders::Kernel;
  auto m_error = [&](int i) { return maxdiff(buf, legs[i].M, kDof * kDof); };
  for (const generated_contenders::Variant &var : generated_contenders::kVariants) {
    const Kernel id = var.id, m = var.m, fd = var.fd, rob = var.robot;
    if (id)
      out.push_back(run(var.name, "leg_inverse_dynamics", nleg, [&, id](int i) { id(&xid[i * 3 * kDof], buf); g_sink[0] += buf[0]; },
                        [&, id](int i) { id(&xid[i * 3 * kDof], buf); return maxdiff(buf, legs[i].id, kDof); }));
    out.push_back(run(var.name, "leg_mass_matrix", nleg, [&, m](int i) { m(legs[i].q, buf); g_sink[0] += buf[0]; },
                      [&, m](int i) { m(legs[i].q, buf); return m_error(i); }));
    out.push_back(run(var.name, "leg_forward_dynamics", nleg, [&, fd](int i) { fd(&xfd[i * 3 * kDof], buf); g_sink[0] += buf[0]; },
                      [&, fd](int i) { fd(&xfd[i * 3 * kDof], buf); return maxdiff(buf, legs[i].fd, kDof); }));
    if (rob)
      out.push_back(run(var.name, "robot_inverse_dynamics", nrob, [&, rob](int i) { rob(&xr[i * rx], buf); g_sink[0] += buf[0]; },
                        [&, rob](int i) { rob(&xr[i * rx], buf);
                                          double e = maxdiff(buf, robots[i].wrench, 6);
                                          for (int k = 0; k < kJ; ++k) e = std::max(e, std::fabs(buf[6 + perm[k]] - robots[i].tau[k]));
                                          return e; }));
  }

  // ---- MuJoCo ----
  char err[1000];
  mjModel *mleg = mj_loadXML(argv[4], nullptr, err, sizeof err), *mrob = mj_loadXML(argv[5], nullptr, err, sizeof err);
  if (!mleg || !mrob) { std::fprintf(stderr, "MuJoCo: %s\n", err); return 2; }
  mjData *dl = mj_makeData(mleg), *dr = mj_makeData(mrob);
  const int site = mj_name2id(mleg, mjOBJ_SITE, foot_name);
  auto setleg = [&](const LegState &s, bool vel) {
    for (int k = 0; k < kDof; ++k) { dl->qpos[k] = s.q[k]; dl->qvel[k] = vel ? s.qd[k] : 0; }
  };
  out.push_back(run("mujoco", "leg_fk", nleg, [&](int i) { setleg(legs[i], false); mj_kinematics(mleg, dl); g_sink[0] += dl->site_xpos[3 * site]; },
                    [&](int i) { setleg(legs[i], false); mj_kinematics(mleg, dl); return maxdiff(dl->site_xpos + 3 * site, legs[i].p, 3); }));
  out.push_back(run("mujoco", "leg_jacobian", nleg,
                    [&](int i) { setleg(legs[i], false); mj_kinematics(mleg, dl); mj_comPos(mleg, dl); mj_jacSite(mleg, dl, buf, nullptr, site); g_sink[0] += buf[0]; },
                    [&](int i) { setleg(legs[i], false); mj_kinematics(mleg, dl); mj_comPos(mleg, dl); mj_jacSite(mleg, dl, buf, nullptr, site); return maxdiff(buf, legs[i].J, 3 * kDof); }));
  out.push_back(run("mujoco", "leg_mass_matrix", nleg,
                    [&](int i) { setleg(legs[i], false); mj_kinematics(mleg, dl); mj_comPos(mleg, dl); mj_crb(mleg, dl); mj_fullM(mleg, dl, buf); g_sink[0] += buf[0]; },
                    [&](int i) { setleg(legs[i], false); mj_kinematics(mleg, dl); mj_comPos(mleg, dl); mj_crb(mleg, dl); mj_fullM(mleg, dl, buf); return maxdiff(buf, legs[i].M, kDof * kDof); }));
  out.push_back(run("mujoco", "leg_bias", nleg,
                    [&](int i) { setleg(legs[i], true); mj_kinematics(mleg, dl); mj_comPos(mleg, dl); mj_comVel(mleg, dl); mj_rne(mleg, dl, 0, buf); g_sink[0] += buf[0]; },
                    [&](int i) { setleg(legs[i], true); mj_kinematics(mleg, dl); mj_comPos(mleg, dl); mj_comVel(mleg, dl); mj_rne(mleg, dl, 0, buf); return maxdiff(buf, legs[i].h, kDof); }));
  auto mj_id = [&](const LegState &s) {
    setleg(s, true);
    for (int k = 0; k < kDof; ++k) dl->qacc[k] = s.qdd[k];
    mj_kinematics(mleg, dl); mj_comPos(mleg, dl); mj_comVel(mleg, dl); mj_rne(mleg, dl, 1, buf);
    for (int k = 0; k < kDof; ++k) buf[k] += mleg->dof_armature[k] * s.qdd[k];  // mj_rne leaves the armature out
  };
  out.push_back(run("mujoco", "leg_inverse_dynamics", nleg, [&](int i) { mj_id(legs[i]); g_sink[0] += buf[0]; },
                    [&](int i) { mj_id(legs[i]); return maxdiff(buf, legs[i].id, kDof); }));
  auto mj_fd = [&](const LegState &s) {
    setleg(s, true);
    for (int k = 0; k < kDof; ++k) dl->qfrc_applied[k] = s.tau[k];
    mj_forward(mleg, dl);
  };
  out.push_back(run("mujoco", "leg_forward_dynamics", nleg, [&](int i) { mj_fd(legs[i]); g_sink[0] += dl->qacc[0]; },
                    [&](int i) { mj_fd(legs[i]); return maxdiff(dl->qacc, legs[i].fd, kDof); }));
  auto mj_robot = [&](const RobotState &s) {
    dr->qpos[0] = dr->qpos[1] = 0; dr->qpos[2] = 0.5; dr->qpos[3] = 1; dr->qpos[4] = dr->qpos[5] = dr->qpos[6] = 0;
    for (int k = 0; k < 3; ++k) { dr->qvel[k] = 0; dr->qvel[3 + k] = s.omega[k]; dr->qacc[k] = s.accel[k]; dr->qacc[3 + k] = s.domega[k]; }
    for (int k = 0; k < kJ; ++k) { dr->qpos[7 + k] = s.q[k]; dr->qvel[6 + k] = s.qd[k]; dr->qacc[6 + k] = s.qdd[k]; }
    mj_inverse(mrob, dr);
  };
  out.push_back(run("mujoco", "robot_inverse_dynamics", nrob, [&](int i) { mj_robot(robots[i]); g_sink[0] += dr->qfrc_inverse[0]; },
                    [&](int i) { mj_robot(robots[i]); return std::max(maxdiff(dr->qfrc_inverse + 6, robots[i].tau, kJ), maxdiff(dr->qfrc_inverse, robots[i].wrench, 6)); }));

  // check everything, warm up, then time all jobs interleaved, repeat by repeat
  for (auto &job : out) job->check();
  for (int r = 0; r < 3; ++r)
    for (auto &job : out) job->loop_pass();
  for (auto &job : out) job->passes.clear();
  std::vector<double> overheads;
  for (int r = 0; r < repeats; ++r)
    for (auto &job : out) {
      const double o = timer_overhead();
      overheads.push_back(o);
      job->timed_pass(o);
    }
  for (int r = 0; r < repeats; ++r)
    for (auto &job : out) job->loop_pass();
  for (const auto &job : out) {
    std::printf("{\"contender\": \"%s\", \"function\": \"%s\", \"median_ns\": %.2f, \"p99_ns\": %.2f, \"max_abs_err\": %.3e, "
                "\"samples\": %d, \"repeats\": %d, \"timer_overhead_ns\": %.2f, \"loop_mean_ns\": %.2f}\n",
                job->contender.c_str(), job->function.c_str(), percentile(job->times, 0.5), percentile(job->times, 0.99),
                job->max_err, job->n, repeats, percentile(overheads, 0.5), percentile(job->passes, 0.5));
  }
  std::fprintf(stderr, "sink %g; timer overhead %.1f-%.1f ns over the passes\n", g_sink[0], percentile(overheads, 0), percentile(overheads, 1));
  mj_deleteData(dl); mj_deleteData(dr); mj_deleteModel(mleg); mj_deleteModel(mrob);
  return 0;
}

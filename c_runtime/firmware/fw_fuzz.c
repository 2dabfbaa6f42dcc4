/*
 * fw_fuzz.c -- libFuzzer harness over every public C entry point.
 *
 *   clang -fsanitize=fuzzer,address,undefined ... fw_fuzz.c libhexgen.a -lm -o fw_fuzz
 *   ./fw_fuzz -max_total_time=60        (hexgen firmware fuzz --seconds 60)
 *
 * Input bytes: [function selector][leg index as a signed byte][doubles ...]; the doubles fill every
 * input array of the selected function (missing bytes are zeros), so NaN, +-Inf, huge, subnormal and
 * negative values reach every argument, and leg indices outside 0..HX_NUM_LEGS-1 reach every leg
 * function. The property checked besides the sanitizers: a function that returns HX_OK never returns
 * a non-finite output (abort() otherwise, which libFuzzer reports as a crash). The warm-started force
 * distribution and control step keep their memory from one input to the next. The MPC (selectors 20-22)
 * plans horizons of 1-4 steps (so that every array fits the input), its arrays overlapping in x[].
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hexgen.h"
#include "hx_control.h"
#include "hx_fdp.h"
#include "hx_mpc.h"
#include "hx_mpc_legs.h"

#define NIN 256

static hx_fdp_workspace fdp_work;
static hx_control_workspace control_work;
static hx_mpc_workspace mpc_work;
/* warm-start memories carried from input to input: whatever an earlier input left in them must never
 * make a later call wrong (the warm path keeps a remembered set only if it is optimal) */
static hx_fdp_warm fdp_warm, control_warm;

static void check(int status, const hx_real *out, int n) {
  int k;
  if (status != HX_OK) return;
  for (k = 0; k < n; ++k)
    if (!isfinite(out[k])) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  hx_real x[NIN], out[NIN];
  const int n = HX_LEG_DOF, N = HX_NUM_JOINTS, L = 3 * HX_NUM_LEGS;
  int which, leg, k;
  size_t count;
  if (size < 2) return 0;
  which = data[0] % 25;
  leg = (int)(int8_t)data[1];
  memset(x, 0, sizeof x);
  count = (size - 2) / sizeof(double);
  if (count > NIN) count = NIN;
  for (k = 0; k < (int)count; ++k) {
    double d;
    memcpy(&d, data + 2 + (size_t)k * sizeof d, sizeof d);
    x[k] = (hx_real)d;
  }
  for (k = 0; k < NIN; ++k) out[k] = 0;
  switch (which) {
    case 0: check(hx_leg_fk(leg, x, out), out, 3); break;
    case 1: check(hx_leg_jacobian(leg, x, out), out, 3 * n); break;
    case 2: check(hx_leg_jdot_qd(leg, x, x + n, out), out, 3); break;
    case 3: check(hx_leg_mass_matrix(leg, x, out), out, n * n); break;
    case 4: check(hx_leg_kinetic_energy(leg, x, x + n, out), out, 1); break;
    case 5: check(hx_leg_bias(leg, x, x + n, x + 2 * n, out), out, n); break;
    case 6: check(hx_leg_inverse_dynamics(leg, x, x + n, x + 2 * n, x + 3 * n, x + 3 * n + 3, out), out, n); break;
    case 7: check(hx_leg_forward_dynamics(leg, x, x + n, x + 2 * n, x + 3 * n, x + 3 * n + 3, out), out, n); break;
    case 8: check(hx_leg_ik(leg, x, out), out, n); break;
    case 9: check(hx_leg_model(leg, x, x + n, x + 2 * n, (hx_leg_model_t *)(void *)out), out,
                  (int)(sizeof(hx_leg_model_t) / sizeof(hx_real))); break;
    case 10: check(hx_robot_model(x, x + N, x + 2 * N, (hx_leg_model_t *)(void *)out), out,
                   HX_NUM_LEGS * (int)(sizeof(hx_leg_model_t) / sizeof(hx_real))); break;
    case 14: check(hx_leg_kinematics(leg, x, x + n, (hx_leg_kinematics_t *)(void *)out), out,
                   (int)(sizeof(hx_leg_kinematics_t) / sizeof(hx_real))); break;
    case 15: check(hx_robot_kinematics(x, x + N, (hx_leg_kinematics_t *)(void *)out), out,
                   HX_NUM_LEGS * (int)(sizeof(hx_leg_kinematics_t) / sizeof(hx_real))); break;
    case 16:
      check(hx_robot_inverse_dynamics_unloaded(x, x + N, x + 2 * N, x + 3 * N, x + 3 * N + 3, x + 3 * N + 6,
                                               x + 3 * N + 9, out, out + N), out, N + 6);
      break;
    case 11:
      check(hx_robot_inverse_dynamics(x, x + N, x + 2 * N, x + 3 * N, x + 3 * N + L, x + 3 * N + L + 3,
                                      x + 3 * N + L + 6, x + 3 * N + L + 9, out, out + N), out, N + 6);
      break;
    case 17: check(hx_legs_inverse_dynamics(x, x + N, x + 2 * N, x + 3 * N, x + 3 * N + 3, out), out, N); break;
    case 12:
    case 18: {
      hx_fdp_input in;
      hx_fdp_output res;
      in.contact_mask = (unsigned)data[1];
      in.fixed_mask = (unsigned)(data[1] >> 3);
      in.transfer = x[0];
      in.f_prev = x + 1;
      in.foot = x + 1 + L;
      in.q = x + 1 + 2 * L;
      in.jacobians = (data[1] & 0x80) ? x + 1 + 2 * L + N : NULL;
      in.wrench = x + 1 + 2 * L + N;
      in.mu = x[2 + 2 * L + N + 6];
      in.tau_max = (data[1] & 0x40) ? x + 64 : NULL;
      in.tau_offset = (data[1] & 0x20) ? x + 100 : NULL;
      in.objective = (int)(data[1] & 1);
      in.weights = (data[1] & 0x10) ? x + 140 : NULL;
      in.sides = (int)(data[1] % 10);
      in.f_min = x[3 + 2 * L + N + 6];
      if ((which == 18 ? hx_fdp_solve_warm(&in, &res, &fdp_work, &fdp_warm) : hx_fdp_solve(&in, &res, &fdp_work)) == HX_OK)
        check(HX_OK, res.f, L);
      break;
    }
    case 20: {
      hx_mpc_command cmd;
      const int steps = 1 + (int)((unsigned)data[1] % HX_MPC_MAX_STEPS);
      cmd.vx = x[13]; cmd.vy = x[14]; cmd.yaw_rate = x[15]; cmd.height = x[16];
      check(hx_mpc_reference(x, &cmd, steps, x[17], x[18], out), out, steps * HX_MPC_STATE);
      break;
    }
    case 21: {
      hx_mpc_input in;
      static hx_mpc_output res;
      unsigned char stance[4 * HX_NUM_LEGS];
      const int steps = 1 + (data[1] & 3);
      for (k = 0; k < steps * HX_NUM_LEGS; ++k) stance[k] = (unsigned char)(x[(200 + k) % NIN] > 0);
      in.steps = (data[1] & 0x10) ? (int)(data[1] >> 5) - 4 : steps;   /* sometimes none or a negative one */
      if (in.steps > steps) in.steps = steps;
      in.x0 = x; in.weights = x + 13; in.x_ref = x + 26; in.feet = x + 78; in.stance = stance;
      in.dt = x[240]; in.force_weight = x[241]; in.mu = x[242]; in.sides = (int)(data[1] % 10);
      in.f_min = x[243]; in.f_max = x[244];
      in.torque_jacobians = (data[1] & 0x80) ? x + 26 : NULL;
      in.tau_offset = (data[1] & 0x40) ? x + 100 : NULL;
      in.tau_max = (data[1] & 0x20) ? x + 150 : NULL;
      in.warm_start = (data[1] & 0x08) != 0;   /* the guess left by any earlier input */
      if (hx_mpc_setup(&hx_mpc_stand_model, &in, &mpc_work) == HX_OK && hx_mpc_solve(&mpc_work, &res) == HX_OK) {
        check(HX_OK, res.f, L);
        check(HX_OK, res.horizon, in.steps * L);
        check(HX_OK, res.predicted, in.steps * HX_MPC_STATE);
      }
      break;
    }
    case 22: {
      hx_mpc_legs_input in;
      static hx_mpc_legs_output res;
      in.q = x; in.qd = x + N; in.body_R = x + 2 * N; in.body_p = x + 2 * N + 9; in.body_v = x + 2 * N + 12;
      in.body_omega = x + 2 * N + 15; in.f_world = x + 2 * N + 18; in.stance_mask = (unsigned)data[1];
      in.swing_start = x + 2 * N + 18 + L; in.swing_end = x + 2 * N + 18 + 2 * L; in.swing_phase = x + 2 * N + 18 + 3 * L;
      in.swing_time = x[230]; in.swing_height = x[231]; in.kp = x[232]; in.kd = x[233]; in.gravity = x[234];
      in.tau_max = (data[1] & 0x80) ? x + 150 : NULL;
      check(hx_mpc_legs_step(&in, &res), res.tau, N);
      break;
    }
    case 23:
    case 24: {   /* the leg derivatives (three outputs, n x n, n x n, n x 3 or n x n) */
      const int nn = n * n;
      const int status = which == 23
          ? hx_leg_inverse_dynamics_derivatives(leg, x, x + n, x + 2 * n, x + 3 * n, x + 3 * n + 3, out, out + nn, out + 2 * nn)
          : hx_leg_forward_dynamics_derivatives(leg, x, x + n, x + 2 * n, x + 3 * n, x + 3 * n + 3, out, out + nn, out + 2 * nn);
      check(status, out, which == 23 ? 2 * nn + 3 * n : 3 * nn);
      break;
    }
    default: {
      hx_control_input in;
      hx_control_output res;
      int status;
      in.q = x; in.qd = x + N; in.x_d = x + 2 * N; in.xd_d = x + 2 * N + L; in.xdd_d = x + 2 * N + 2 * L;
      in.gravity = x + 2 * N + 3 * L; in.omega = in.gravity + 3; in.domega = in.gravity + 6; in.accel = in.gravity + 9;
      in.wrench_ext = (data[1] & 0x80) ? in.gravity + 12 : NULL;
      in.kp = x + 150; in.kv = x + 170;
      in.contact_mask = (unsigned)data[1]; in.fixed_mask = (unsigned)(data[1] >> 4);
      in.transfer = x[200]; in.f_prev = x + 201; in.mu = x[220];
      in.tau_max = (data[1] & 0x40) ? x + 221 : NULL;
      in.sides = (int)(data[1] % 10); in.f_min = x[240]; in.damping = x[241]; in.platform_servo = data[1] & 1;
      in.q_posture = (data[1] & 0x20) ? x + 150 : NULL; in.posture_kp = x[242]; in.posture_kv = x[243];
      status = which == 19 ? hx_control_step_warm(&in, &res, &control_work, &control_warm)
                           : hx_control_step(&in, &res, &control_work);
      /* every status but the fatal ones leaves torques to apply: they must be finite */
      if (status != HX_ERR_NULL && status != HX_ERR_NONFINITE_INPUT && status != HX_ERR_BAD_PARAMETER &&
          status != HX_ERR_NONFINITE_OUTPUT) check(HX_OK, res.tau, N);
      break;
    }
  }
  return 0;
}

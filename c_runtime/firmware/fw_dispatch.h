/*
 * fw_dispatch.h -- calls the entry point of one verification vector (hx_vectors.h) with its inputs;
 * shared by the vector runner (fw_vectors.c) and the instruction counter (fw_count.c). Include after
 * hx_vectors.h. Outputs in out[] in the layout of the expected values; returns the entry point's status.
 */
#ifndef FW_DISPATCH_H
#define FW_DISPATCH_H

#include <stddef.h>

#include "hexgen.h"
#include "hx_control.h"
#include "hx_fdp.h"
#include "hx_mpc.h"

/* room for the outputs of any vector: the MPC's are every step's forces */
#define FW_MAX_OUT (3 * HX_NUM_LEGS * HX_MPC_MAX_STEPS > 256 ? 3 * HX_NUM_LEGS * HX_MPC_MAX_STEPS : 256)

static hx_fdp_workspace fdp_work;
static hx_control_workspace control_work;
static hx_fdp_output fdp_out;
static hx_control_output control_out;
static hx_mpc_workspace mpc_work;
static hx_mpc_output mpc_out;

static void fill(hx_real *dst, hx_real v, int n) {
  int i;
  for (i = 0; i < n; ++i) dst[i] = v;
}

static int fw_run(const hx_vector *v, hx_real *out) {
  const hx_real *x = hx_vec_in + v->in;
  const int n = HX_LEG_DOF, N = HX_NUM_JOINTS, L = 3 * HX_NUM_LEGS;
  switch (v->function) {
    case 0: return hx_leg_fk(v->leg, x, out);
    case 1: return hx_leg_jacobian(v->leg, x, out);
    case 2: return hx_leg_jdot_qd(v->leg, x, x + n, out);
    case 3: return hx_leg_mass_matrix(v->leg, x, out);
    case 4: return hx_leg_kinetic_energy(v->leg, x, x + n, out);
    case 5: return hx_leg_bias(v->leg, x, x + n, x + 2 * n, out);
    case 6: return hx_leg_inverse_dynamics(v->leg, x, x + n, x + 2 * n, x + 3 * n, x + 3 * n + 3, out);
    case 7:
    case 13: return hx_leg_forward_dynamics(v->leg, x, x + n, x + 2 * n, x + 3 * n, x + 3 * n + 3, out);
    case 8: {
      hx_real q[HX_LEG_DOF];
      int status = hx_leg_ik(v->leg, x, q);
      return status != HX_OK ? status : hx_leg_fk(v->leg, q, out);   /* FK(IK(p)) against p */
    }
    case 9: return hx_leg_model(v->leg, x, x + n, x + 2 * n, (hx_leg_model_t *)(void *)out);
    case 14: return hx_leg_kinematics(v->leg, x, x + n, (hx_leg_kinematics_t *)(void *)out);
    case 10:
      return hx_robot_inverse_dynamics(x, x + N, x + 2 * N, x + 3 * N, x + 3 * N + L, x + 3 * N + L + 3,
                                       x + 3 * N + L + 6, x + 3 * N + L + 9, out, out + N);
    case 11: {
      hx_fdp_input in;
      int status, k;
      in.contact_mask = (unsigned)x[0];
      in.fixed_mask = 0;
      in.transfer = 1;
      in.f_prev = NULL;
      in.foot = x + 1;
      in.q = x + 1 + L;
      in.jacobians = NULL;
      in.wrench = x + 1 + L + N;
      in.mu = x[1 + L + N + 6];
      in.tau_max = NULL;
      in.tau_offset = NULL;
      in.objective = HX_FDP_OBJECTIVE_FORCE;
      in.weights = NULL;
      in.sides = 0;
      in.f_min = 0;
      status = hx_fdp_solve(&in, &fdp_out, &fdp_work);
      for (k = 0; k < L; ++k) out[k] = fdp_out.f[k];
      return status;
    }
    case 12: {
      hx_control_input in;
      hx_real kp[3 * HX_NUM_LEGS], kv[3 * HX_NUM_LEGS];
      const hx_real *tail = x + 2 * N + 3 * L + 12;
      int status, k;
      fill(kp, tail[0], L);
      fill(kv, tail[1], L);
      in.q = x;
      in.qd = x + N;
      in.x_d = x + 2 * N;
      in.xd_d = x + 2 * N + L;
      in.xdd_d = x + 2 * N + 2 * L;
      in.gravity = x + 2 * N + 3 * L;
      in.omega = in.gravity + 3;
      in.domega = in.gravity + 6;
      in.accel = in.gravity + 9;
      in.wrench_ext = NULL;
      in.kp = kp;
      in.kv = kv;
      in.contact_mask = (unsigned)tail[2];
      in.fixed_mask = 0;
      in.transfer = 1;
      in.f_prev = NULL;
      in.mu = tail[3];
      in.tau_max = NULL;
      in.sides = 0;
      in.f_min = 0;
      in.damping = 0;
      in.platform_servo = 1;
      in.q_posture = NULL;
      in.posture_kp = in.posture_kv = 0;
      status = hx_control_step(&in, &control_out, &control_work);
      for (k = 0; k < N; ++k) out[k] = control_out.tau[k];
      for (k = 0; k < L; ++k) out[N + k] = control_out.f[k];
      return status;
    }
    case 15:     /* one MPC iteration: hx_mpc_setup + hx_mpc_solve on the stand model (hexgen.check.vectors._mpc) */
    case 16: {   /* the same warm-started from the active set the last MPC vector left in the workspace */
      hx_mpc_input in;
      unsigned char stance[HX_MPC_MAX_STEPS * HX_NUM_LEGS];
      const int S = (int)x[0];
      const hx_real *p = x + 8 + 2 * HX_MPC_STATE;
      int status, k;
      if (S < 1 || S > HX_MPC_MAX_STEPS) return -1;
      in.steps = S;
      in.dt = x[1];
      in.force_weight = x[2];
      in.mu = x[3];
      in.sides = (int)x[4];
      in.f_min = x[5];
      in.f_max = x[6];
      in.x0 = x + 8;
      in.weights = x + 8 + HX_MPC_STATE;
      in.x_ref = p;
      p += S * HX_MPC_STATE;
      for (k = 0; k < S * HX_NUM_LEGS; ++k) stance[k] = (unsigned char)(p[k] != 0);
      in.stance = stance;
      p += S * HX_NUM_LEGS;
      in.feet = p;
      p += S * HX_NUM_LEGS * 3;
      in.torque_jacobians = in.tau_offset = in.tau_max = NULL;
      in.warm_start = v->function == 16;
      if (x[7] != 0) {
        in.torque_jacobians = p;
        in.tau_offset = p + HX_NUM_LEGS * 3 * HX_LEG_DOF;
        in.tau_max = in.tau_offset + HX_NUM_JOINTS;
      }
      status = hx_mpc_setup(&hx_mpc_stand_model, &in, &mpc_work);
      if (status == HX_OK) status = hx_mpc_solve(&mpc_work, &mpc_out);
      for (k = 0; k < S * HX_NUM_LEGS * 3; ++k) out[k] = mpc_out.horizon[k];
      return status;
    }
    default: return -1;
  }
}

#endif

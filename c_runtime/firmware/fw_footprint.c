/*
 * fw_footprint.c -- the smallest program that uses one public entry point, for the flash/RAM figures:
 * linked with --gc-sections, the image holds exactly that entry point's closure (generated code,
 * runtime, libm, libgcc) plus the startup code; an image built with FW_ENTRY_NONE is the baseline
 * subtracted from the others. Select the entry point with -DFW_ENTRY_<NAME>; FW_ENTRY_ALL uses every
 * one (the whole library a firmware would link).
 * Workspaces are static (.bss): the caller provides them in firmware too, and they count as RAM.
 */
#include <stddef.h>

#include "hexgen.h"
#include "hx_control.h"
#include "hx_fdp.h"
#include "hx_mpc.h"
#include "hx_mpc_legs.h"

/* volatile: the compiler must not fold the calls away or know the inputs */
static volatile hx_real input[64];
static hx_real output[64];

#if defined(FW_ENTRY_ALL)
#define FW_ENTRY_FK
#define FW_ENTRY_JACOBIAN
#define FW_ENTRY_JDOT_QD
#define FW_ENTRY_MASS_MATRIX
#define FW_ENTRY_KINETIC_ENERGY
#define FW_ENTRY_BIAS
#define FW_ENTRY_INVERSE_DYNAMICS
#define FW_ENTRY_FORWARD_DYNAMICS
#define FW_ENTRY_IK
#define FW_ENTRY_LEG_KINEMATICS
#define FW_ENTRY_LEG_MODEL
#define FW_ENTRY_ROBOT_INVERSE_DYNAMICS
#define FW_ENTRY_FDP
#define FW_ENTRY_CONTROL_STEP
#define FW_ENTRY_MPC
#define FW_ENTRY_MPC_LEGS
#endif

#if defined(FW_ENTRY_FDP)
static hx_fdp_workspace fdp_work;
static hx_fdp_output fdp_result;
#endif
#if defined(FW_ENTRY_CONTROL_STEP)
static hx_control_workspace control_work;
static hx_control_output control_result;
#endif
#if defined(FW_ENTRY_MPC)
static hx_mpc_workspace mpc_work;   /* at the bounds the build defines (HX_MPC_MAX_STEPS, HX_MPC_MAX_BLOCKS) */
static hx_mpc_output mpc_result;
#endif

int main(void) {
  hx_real x[64];
  int k, status = 0;
  for (k = 0; k < 64; ++k) x[k] = input[k];
  (void)x;
  (void)output;
#if defined(FW_ENTRY_FK)
  status |= hx_leg_fk(0, x, output);
#endif
#if defined(FW_ENTRY_JACOBIAN)
  status |= hx_leg_jacobian(0, x, output);
#endif
#if defined(FW_ENTRY_JDOT_QD)
  status |= hx_leg_jdot_qd(0, x, x + 8, output);
#endif
#if defined(FW_ENTRY_MASS_MATRIX)
  status |= hx_leg_mass_matrix(0, x, output);
#endif
#if defined(FW_ENTRY_KINETIC_ENERGY)
  status |= hx_leg_kinetic_energy(0, x, x + 8, output);
#endif
#if defined(FW_ENTRY_BIAS)
  status |= hx_leg_bias(0, x, x + 8, x + 16, output);
#endif
#if defined(FW_ENTRY_INVERSE_DYNAMICS)
  status |= hx_leg_inverse_dynamics(0, x, x + 8, x + 16, x + 24, x + 28, output);
#endif
#if defined(FW_ENTRY_FORWARD_DYNAMICS)
  status |= hx_leg_forward_dynamics(0, x, x + 8, x + 16, x + 24, x + 28, output);
#endif
#if defined(FW_ENTRY_IK)
  status |= hx_leg_ik(0, x, output);
#endif
#if defined(FW_ENTRY_LEG_KINEMATICS)
  {
    static hx_leg_kinematics_t kinematics;
    status |= hx_leg_kinematics(0, x, x + 8, &kinematics);
  }
#endif
#if defined(FW_ENTRY_LEG_MODEL)
  {
    static hx_leg_model_t model;
    status |= hx_leg_model(0, x, x + 8, x + 16, &model);
  }
#endif
#if defined(FW_ENTRY_ROBOT_INVERSE_DYNAMICS)
  {
    static hx_real q[HX_NUM_JOINTS], f[3 * HX_NUM_LEGS], tau[HX_NUM_JOINTS];
    status |= hx_robot_inverse_dynamics(q, q, q, f, x, x, x, x, tau, output);
  }
#endif
#if defined(FW_ENTRY_FDP)
  {
    static hx_real feet[3 * HX_NUM_LEGS], q[HX_NUM_JOINTS];
    hx_fdp_input in = {0};
    in.contact_mask = (unsigned)x[0];
    in.foot = feet;
    in.q = q;
    in.wrench = x;
    in.mu = x[1];
    status |= hx_fdp_solve(&in, &fdp_result, &fdp_work);
  }
#endif
#if defined(FW_ENTRY_CONTROL_STEP)
  {
    static hx_real q[HX_NUM_JOINTS], feet[3 * HX_NUM_LEGS];
    hx_control_input in = {0};
    in.q = in.qd = q;
    in.x_d = in.xd_d = in.xdd_d = in.kp = in.kv = feet;
    in.gravity = in.omega = in.domega = in.accel = x;
    in.contact_mask = (unsigned)x[0];
    in.mu = x[1];
    in.platform_servo = 1;
    status |= hx_control_step(&in, &control_result, &control_work);
  }
#endif
#if defined(FW_ENTRY_MPC)
  {   /* one MPC iteration: the reference from a command, the horizon QP, its solution */
    static hx_real x_ref[HX_MPC_MAX_STEPS * HX_MPC_STATE], feet[HX_MPC_MAX_STEPS * HX_NUM_LEGS * 3];
    static unsigned char stance[HX_MPC_MAX_STEPS * HX_NUM_LEGS];
    hx_mpc_command command;
    hx_mpc_input in = {0};
    command.vx = x[0];
    command.vy = x[1];
    command.yaw_rate = x[2];
    command.height = x[3];
    in.steps = HX_MPC_MAX_STEPS;
    in.dt = x[4];
    in.x0 = x + 8;
    in.x_ref = x_ref;
    in.stance = stance;
    in.feet = feet;
    in.weights = x + 24;
    in.force_weight = x[5];
    in.mu = x[6];
    in.f_min = 0;
    in.f_max = x[7];
    in.torque_jacobians = feet;
    status |= hx_mpc_reference(x + 8, &command, HX_MPC_MAX_STEPS, x[4], x[5], x_ref);
    status |= hx_mpc_setup(&hx_mpc_stand_model, &in, &mpc_work);
    status |= hx_mpc_solve(&mpc_work, &mpc_result);
  }
#endif
#if defined(FW_ENTRY_MPC_LEGS)
  {   /* the legs under the plan: stance inverse dynamics, swing feet on their trajectory */
    static hx_real q[HX_NUM_JOINTS], f[3 * HX_NUM_LEGS], phase[HX_NUM_LEGS];
    static hx_mpc_legs_output legs_out;
    hx_mpc_legs_input in = {0};
    in.q = in.qd = q;
    in.body_R = in.body_p = in.body_v = in.body_omega = x;
    in.f_world = in.swing_start = in.swing_end = f;
    in.swing_phase = phase;
    in.stance_mask = (unsigned)x[0];
    in.swing_time = x[1];
    in.gravity = x[2];
    status |= hx_mpc_legs_step(&in, &legs_out);
  }
#endif
  return status;
}

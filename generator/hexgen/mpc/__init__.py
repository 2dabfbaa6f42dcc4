"""Model-predictive control on the single-rigid-body (centroidal) model -- issue 26, first layer.

  (the single-rigid-body model itself -- mass, centre of mass, composite inertia, legs included -- is
  hexgen.emit.centroidal: generation emits it into hx_mpc.c)
  dynamics   -- the convex-MPC linearisation about the reference yaw (Di Carlo et al. 2018) and its exact
                zero-order-hold discretisation
  horizon    -- the reference trajectory from a velocity command, and the condensed horizon QP (cost,
                friction pyramids, normal-force bounds, no force on swing feet) over a contact schedule
  gait       -- trot, pace, bound (flight phases with a duty below 0.5) and stand as phase offsets and a
                duty factor; the Raibert foothold with a capture-point term; the swing trajectory

Plain NumPy data in and out: the reference the generated C (hx_mpc.h: hx_mpc_reference, hx_mpc_setup,
hx_mpc_solve) is tested against, and the planner's Python side (docs/mpc.md). Conventions: world frame z up,
SI units, f_i the force of the ground ON foot i, Euler angles roll-pitch-yaw (Z-Y-X), angular velocity
in the world frame.
"""

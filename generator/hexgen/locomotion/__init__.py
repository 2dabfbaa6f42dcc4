"""Dynamic locomotion on the generated convex MPC: trot, pace and bound on MuJoCo (issue 26).

  gait       -- trot, pace, bound (flight phases with a duty below 0.5) and stand as phase offsets and a
                duty factor; the Raibert foothold with a capture-point term; the swing trajectory (NumPy: the
                reference hx_mpc_swing_point and hx_mpc_foothold are tested against)
  schedule   -- which feet are down when: the gait's phase offsets, with stand -> gait -> stand transitions
                (a stop lets every swing foot finish its swing)
  controller -- one control period: the MPC re-planned every `replan` (hx_mpc_reference, hx_mpc_setup,
                hx_mpc_solve) and the legs (hx_mpc_legs_step), all in the generated C
  run        -- the closed loop on the MuJoCo plant (the original URDF for imported robots), pushes, the log
  metrics    -- what the run achieved, from the log: velocity tracking, height, slip, torques, MPC status
  output     -- summary.json, log.npz, plots (commanded vs measured velocity, gait diagram, forces)

World frame z up, SI units; the MPC's conventions are hx_mpc.h's.
"""

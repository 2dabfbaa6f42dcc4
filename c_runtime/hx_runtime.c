/*
 * hx_runtime.c -- status strings (the checks shared by every wrapper are inline in hx_runtime.h).
 */
#include <math.h>
#include <stddef.h>

#include "hx_runtime.h"

const char *hx_status_string(int status) {
  switch (status) {
    case HX_OK: return "ok";
    case HX_ERR_NULL: return "a required pointer is NULL";
    case HX_ERR_LEG_INDEX: return "leg index out of range";
    case HX_ERR_NONFINITE_INPUT: return "an input is NaN or infinite";
    case HX_ERR_UNREACHABLE: return "target point out of the leg's reach";
    case HX_ERR_SINGULAR: return "singular matrix";
    case HX_ERR_NONFINITE_OUTPUT: return "result is not finite";
    case HX_ERR_UNSUPPORTED: return "not available for this leg structure";
    case 8: return "force distribution infeasible: the feet cannot balance the wrench within the constraints";
    case 9: return "bad parameter";
    case 10: return "fewer than 3 supporting feet for a full wrench";
    case 11: return "supporting feet are collinear";
    case 12: return "iteration bound reached";
    case 13: return "a torque was clamped to its limit";
    case 14: return "the solution broke a promised constraint beyond the stated tolerance";
    case HX_ERR_NOT_CONVERGED: return "inverse kinematics did not converge (the point is within the leg's reach bound)";
    default: return "unknown status";
  }
}

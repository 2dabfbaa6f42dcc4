"""Analytic inverse kinematics of a yaw-pitch-pitch leg (Paul's method, paper Sec. 2), in the mount frame.

Applies to 3-joint legs whose joint 2 is perpendicular to joint 1 (gamma_2 = 0, alpha_2 = +-90 deg) and
whose joint 3 and contact row are parallel to joint 2 (alpha_3 = 0, contact alpha = 0); offsets along
the pitch axes (r_2, b_3, r_3, contact b and r) are allowed. That covers the paper's Table 1.

Branches: theta_1 puts the foot on the positive-x side of the coxa (foot in front of the hip axis);
``ik_knee`` = +1 takes the positive root of the planar knee angle, -1 the negative.
Outputs q (wrapped to (-pi, pi]) and two reach margins that are >= 0 for a reachable point. The roots
are taken of |margin|: a point on the boundary (leg fully stretched, or the foot on the coxa's
cylinder) can come out a few units in the last place negative by rounding, and the wrapper accepts
margins down to -64 epsilon as the boundary itself; further out, the wrapper reports it unreachable
and the angles are not used.
"""

from __future__ import annotations

import sympy as sp

from ..description.model import LegModel
from .mdh import cos_sin, exact


def supports_analytic_ik(model: LegModel) -> str | None:
    """None if the analytic IK applies, else the reason it does not."""
    if model.dof != 3:
        return f"analytic IK needs 3 joints, this leg model has {model.dof}"
    j2, j3, c = model.joints[1], model.joints[2], model.contact
    if j2.gamma.degrees != 0 or j2.alpha.degrees not in (90, -90):
        return "analytic IK needs gamma_2 = 0 and alpha_2 = +-90 deg"
    if j3.alpha.degrees != 0 or c.alpha.degrees != 0:
        return "analytic IK needs alpha_3 = 0 and contact alpha = 0"
    if j3.d == 0 or c.d == 0:
        return "analytic IK needs a nonzero d_3 and contact d (the two pitch links)"
    return None


def inverse_kinematics(model: LegModel, p) -> tuple[sp.Matrix, sp.Matrix]:
    """Joint angles reaching contact point p (mount frame). Returns (q, reach margins)."""
    j1, j2, j3, c = model.joints[0], model.joints[1], model.joints[2], model.contact
    s_alpha = 1 if j2.alpha.degrees == 90 else -1
    lateral = exact(j2.r) + exact(j3.b) + exact(j3.r) + exact(c.b) + exact(c.r)
    y1 = -s_alpha * lateral                               # foot's y in frame 1 (constant)
    rho2 = p[0] ** 2 + p[1] ** 2
    reach_coxa = rho2 - y1 ** 2
    x1 = sp.sqrt(sp.Abs(reach_coxa))
    theta1 = sp.atan2(p[1], p[0]) - sp.atan2(y1, x1)
    u = x1 - exact(j2.d)
    v = s_alpha * (p[2] - exact(j1.r) - exact(j2.b))
    a, cl = exact(j3.d), exact(c.d)
    d_cos = (u ** 2 + v ** 2 - a ** 2 - cl ** 2) / (2 * a * cl)
    reach_knee = 1 - d_cos ** 2
    phi3 = model.ik_knee * sp.atan2(sp.sqrt(sp.Abs(reach_knee)), d_cos)
    phi2 = sp.atan2(v, u) - sp.atan2(cl * sp.sin(phi3), a + cl * sp.cos(phi3))
    theta2 = phi2 - _angle(j3.gamma)
    theta3 = phi3 - _angle(c.gamma)
    thetas = (theta1, theta2, theta3)
    q = [_wrap(t - _angle(j.theta_offset)) for t, j in zip(thetas, model.joints)]
    return sp.Matrix(q), sp.Matrix([reach_coxa, reach_knee])


def _angle(angle) -> sp.Expr:
    cs = cos_sin(angle)
    return sp.atan2(cs[1], cs[0]) if cs[1] != 0 or cs[0] != 1 else sp.Integer(0)


def _wrap(x: sp.Expr) -> sp.Expr:
    return sp.atan2(sp.sin(x), sp.cos(x))

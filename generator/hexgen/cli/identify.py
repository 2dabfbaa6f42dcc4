"""`hexgen identify`: base inertial parameters from a logged motion, and the exciting motion to log."""

from __future__ import annotations

import argparse
import math
import hashlib
import sys
import tempfile
from pathlib import Path

import numpy as np

from .common import write_file_atomically

MAX_CONDITION = 1e3       # of the observation matrix, columns scaled: above it the fit is refused
MIN_SAMPLES = 500        # fewer cannot be filtered, split and fitted
MAX_REL_STD = 20.0        # % : a base parameter with a larger relative standard deviation is reported
# What a bench log of a rigid robot gives (docs/identification.md: held-out errors <= 2 % with sensor noise):
MAX_HELDOUT = 0.10        # least squares held-out error above this: the model does not explain the log
CONSISTENT_SLACK = 0.005  # the consistent fit may be worse than least squares by 2x + this, no more
MASS_FACTOR = 3.0         # identified link masses beyond x3 or /3 of the prior's are refused
FRICTION_HINT = 0.02      # held-out error above which a description without friction gets the hint to add it


def register(sub) -> None:
    p = sub.add_parser("identify", help="identify the base inertial parameters from a bench log; "
                       "write the updated description (or plan an exciting motion)")
    p.add_argument("config", help="the prior robot description (TOML)")
    p.add_argument("log", nargs="?", help="log to identify from: NPZ or CSV (docs/identification.md)")
    p.add_argument("-o", "--output", required=True,
                   help="the updated description (TOML); with --plan-excitation the trajectory (NPZ)")
    p.add_argument("--plan-excitation", action="store_true",
                   help="write a Fourier-series joint trajectory within the limits that excites every base parameter")
    p.add_argument("--period", type=_number_in(1.0, 1000.0, "s"), default=10.0, help="excitation period (s) [10]")
    p.add_argument("--rate", type=_number_in(10.0, 1e5, "Hz"), default=1000.0,
                   help="sample rate of the planned trajectory (Hz) [1000]")
    p.add_argument("--holdout", type=float, default=0.25, help="share of the log (its end) kept out of the fit [0.25]")
    p.add_argument("--cutoff", type=float, help="low-pass cut-off (Hz) [the log's rate / 200]")
    p.add_argument("--torque-constant", type=_number_in(1e-9, 1e6, "N*m/A"),
                   help="N*m/A at the joint, when the log has motor currents")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_identify)


def _number_in(lo: float, hi: float, unit: str):
    """An argparse type: a finite number in [lo, hi] (a planned trajectory of period x rate samples is allocated)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number ({unit})") from None
        if not lo <= value <= hi:   # also nan and inf
            raise argparse.ArgumentTypeError(f"{text} is outside {lo:g} .. {hi:g} {unit}")
        return value
    return parse


def _say(quiet):
    return (lambda m: None) if quiet else (lambda m: print(f"[identify] {m}", file=sys.stderr))


def cmd_identify(args) -> int:
    from ..toolchain.model import build_model
    from ..description import DescriptionError, load_robot
    from ..emit.writer import refuse_overwriting_inputs
    say = _say(args.quiet)
    refuse_overwriting_inputs(args.output, {"prior description": args.config, "log": args.log})
    robot = load_robot(args.config)
    if not args.plan_excitation and not args.log:
        raise DescriptionError(args.config, "log", "no log given", "pass the log to identify from, or --plan-excitation")
    log = None if args.plan_excitation else _checked_log(robot, args)   # before minutes of building: a bad log says so at once
    with tempfile.TemporaryDirectory(prefix="hexgen-identify-") as tmp:
        say(f"generating and building {robot.name}'s regressors")
        _, lib = build_model(robot, Path(tmp))
        if args.plan_excitation:
            return _plan(robot, lib, args, say)
        return _identify(robot, lib, log, args, say)


def _checked_log(robot, args):
    from ..identify.log import LogError, read_log
    log = read_log(args.log, robot, args.torque_constant)
    if len(log.t) < MIN_SAMPLES:
        raise LogError(args.log, "t", f"only {len(log.t)} samples", f"log at least {MIN_SAMPLES} (a few seconds of "
                       "the excitation; --plan-excitation's period is 10 s)")
    lowest = max(log.rate / 1e4, 4.0 / float(log.t[-1] - log.t[0]))   # a filter a few log lengths long at most
    if args.cutoff is not None and not lowest <= args.cutoff < 0.5 * log.rate:
        raise LogError(args.log, "--cutoff", f"{args.cutoff:g} Hz is outside {lowest:.3g} Hz (slower would filter "
                       f"the motion away) .. {0.5 * log.rate:g} Hz (the log's Nyquist frequency)",
                       f"pick a cut-off in that range, e.g. {log.rate / 200:g} Hz")
    if not 0 < args.holdout < 0.9:
        raise LogError(args.log, "--holdout", f"{args.holdout} is outside (0, 0.9)", "keep a quarter: --holdout 0.25")
    return log


def _plan(robot, lib, args, say) -> int:
    from ..description import DescriptionError
    from ..identify.excitation import LIMIT_MARGIN, plan_excitation
    for model in robot.leg_models:
        for jt in model.joints:
            if jt.upper.radians - jt.lower.radians < 4 * LIMIT_MARGIN:
                raise DescriptionError(args.config, f"leg_models.{model.name}.joints.{jt.name}", f"the range "
                                       f"{jt.lower.radians:.3g} .. {jt.upper.radians:.3g} rad is too narrow to excite "
                                       f"(the plan keeps {LIMIT_MARGIN:g} rad inside each limit and needs as much to move)",
                                       f"give the joint at least {4 * LIMIT_MARGIN:g} rad between lower and upper")
    g = np.array([0.0, 0.0, -float(robot.gravity)])
    n = robot.leg_dof
    trajs, lines, planned = [], [], {}
    for j, leg in enumerate(robot.legs):
        # legs of one model whose mounts tilt alike see gravity alike in their mount frame: one plan serves them
        key = (leg.model.name, round(leg.mount.alpha.radians, 12))
        if key in planned:
            trajs.append(planned[key][0])
            lines.append(f"  leg {leg.name}: as leg {planned[key][1]} (same model and mount tilt)")
            continue
        say(f"planning the excitation of leg {leg.name}")
        reg = (lambda j: lambda q, qd, qdd, gg: lib.leg_regressor(j, q, qd, qdd, gg))(j)
        vmax = [float(jt.velocity_max) if jt.velocity_max else None for jt in leg.model.joints]
        traj, cond = plan_excitation(reg, [jt.lower.radians for jt in leg.model.joints],
                                     [jt.upper.radians for jt in leg.model.joints],
                                     None if None in vmax else vmax, period=args.period, seed=j, g=g,
                                     sizes=lib.leg_base_parameters(j))
        trajs.append(traj)
        planned[key] = (traj, leg.name)
        lines.append(f"  leg {leg.name}: condition number {cond:.3g} ({len(lib.leg_base_parameter_names(j))} base parameters)")
    t = np.arange(0.0, args.period, 1.0 / args.rate)
    parts = [trj.at(t) for trj in trajs]
    out = {"t": t, "q": np.hstack([p[0] for p in parts]), "qd": np.hstack([p[1] for p in parts]),
           "qdd": np.hstack([p[2] for p in parts]), "period": np.array(args.period),
           "a": np.stack([trj.a for trj in trajs]), "b": np.stack([trj.b for trj in trajs]),
           "centre": np.stack([trj.centre for trj in trajs])}
    _save_npz(Path(args.output), out)
    print(f"hexgen identify --plan-excitation: {robot.name}, period {args.period:g} s, {n} joints per leg")
    print("\n".join(lines))
    print(f"wrote {args.output}: t, q, qd, qdd (rad, rad/s, rad/s^2) to follow on a bench, body fixed, then log t, q, tau")
    return 0


def _save_npz(path: Path, arrays: dict) -> None:
    from ..emit.writer import OutputFolderError
    if path.is_dir() or not path.parent.is_dir():
        raise OutputFolderError(f"-o {path}: pass a file name in an existing folder")
    with tempfile.NamedTemporaryFile(dir=path.parent, prefix=f".{path.name}.", suffix=".npz", delete=False) as fh:
        np.savez(fh, **arrays)
    Path(fh.name).replace(path)


def _identify(robot, lib, log, args, say) -> int:
    from ..description import DescriptionError
    from ..identify.consistency import consistent_fit
    from ..identify.log import LogError
    from ..identify.solve import filtered_states, fit_model, least_excited, prediction_error
    from ..identify.write import check_round_trip, link_values, updated_text
    from ..symbolic.base_parameters import base_parameters
    g = np.array([0.0, 0.0, -float(robot.gravity)])
    states = filtered_states(log, args.cutoff)
    say(f"{len(log.t)} samples at {log.rate:.0f} Hz, low-pass {states[5]:.1f} Hz (zero phase), {len(states[0])} rows kept")
    identified, report = {}, []
    for model in robot.leg_models:
        legs = [j for j, leg in enumerate(robot.legs) if leg.model.name == model.name]
        names = lib.leg_base_parameter_names(legs[0])
        fit = fit_model(lib, legs, names, lib.leg_base_parameters(legs[0]), states, robot.leg_dof, g, args.holdout)
        if fit.condition > MAX_CONDITION:
            weak = ", ".join(least_excited(fit))
            raise LogError(args.log, "excitation", f"base parameters {weak} of leg model {model.name} are not excited: "
                           f"condition number {fit.condition:.3g} (limit {MAX_CONDITION:g})",
                           "record a longer or richer trajectory, e.g. with --plan-excitation")
        base = base_parameters(model)
        P = np.array(base.coefficients())
        x_prior = np.array([float(p.value) for p in base.standard])
        x, status = consistent_fit(fit.W, fit.y, P, x_prior, model.dof)
        if x is None:
            raise LogError(args.log, "fit", f"no physically consistent parameters for leg model {model.name} ({status})",
                           "check the log's torque signs and units against the description")
        pi_c = P @ x
        identified[model.name] = link_values(x, model.dof)
        err = {"prior": prediction_error(fit, fit.prior), "least squares": prediction_error(fit, fit.ols),
               "consistent": prediction_error(fit, pi_c)}
        _refuse_implausible(args.log, model, fit, err, identified[model.name])
        if not model.has_friction and err["least squares"] > FRICTION_HINT:
            print(f"hexgen identify: warning: leg model {model.name} predicts the held-out torques to "
                  f"{100 * err['least squares']:.1f} % and its description has no joint friction, so none is fitted: "
                  "if the joints have friction, add viscous_friction and coulomb_friction to them (any value) and "
                  "identify again", file=sys.stderr)
        report.append((model, fit, pi_c, err))
    digest = hashlib.sha256(Path(args.log).read_bytes()).hexdigest()[:16]
    comment = [f"Inertial parameters identified by `hexgen identify` from {Path(args.log).name} (sha256 {digest}...),",
               f"{len(log.t)} samples at {log.rate:.0f} Hz, prior {Path(args.config).name}. Per leg model, the base parameters",
               "were fitted by weighted least squares; the link values below are the physically consistent standard",
               "parameters (pseudo-inertia LMI) that fit them and are closest to the prior."]
    for model, fit, pi_c, err in report:
        comment.append(f"  {model.name}: condition number {fit.condition:.3g}, held-out torque error "
                       f"{100 * err['consistent']:.2f} % RMS of the range (prior {100 * err['prior']:.2f} %)"
                       + (f"; no motion on a level bench excites {', '.join(fit.unobserved)} (kept near the prior)"
                          if fit.unobserved else ""))
    out_text = updated_text(Path(args.config).read_text(), identified, comment)
    try:
        check_round_trip(out_text, Path(args.output), identified)
    except ValueError as e:   # a layout the rewriter does not know (e.g. links as inline tables): nothing written
        raise DescriptionError(args.config, "leg_models", f"the identified values could not be written into this "
                               f"file's layout ({e})", "write each link as a [leg_models.MODEL.joints.link] table "
                               "with mass, com and inertia, as hexgen import does") from None
    write_file_atomically(Path(args.output), out_text, "-o")
    _print_report(robot, report)
    print(f"wrote {args.output}: regenerate with `hexgen generate {args.output} -o FOLDER`, check with `hexgen verify {args.output}`")
    return 0


def _likely_cause(fit, model) -> str:
    """What a log that no physical robot explains most likely got wrong: the log's torques against the prior
    model's on the held-out samples, as one factor (-1: sign flipped, 1000: mN*m, ...); without such a factor,
    friction the description does not model, where it models none (the commonest reason on a real bench)."""
    generic = _torque_factor_cause(fit)
    if generic is not None:
        return generic
    if not model.has_friction:
        return ("the description models no joint friction: if the joints have some, add viscous_friction and "
                "coulomb_friction to them (any values) and identify again; else check the torque columns' joint "
                "order, units (N*m) and signs against the description")
    return "check the joint order of the torque columns, their units (N*m) and signs against the description"


def _torque_factor_cause(fit) -> str | None:
    pred, y = fit.holdout_W @ fit.prior, fit.holdout_y
    factor = float(pred @ y / max(float(pred @ pred), 1e-300))
    r = abs(float(np.corrcoef(pred, y)[0, 1])) if np.std(pred) > 0 and np.std(y) > 0 else math.nan   # nan: no spread to correlate, neither alike nor unrelated
    alike = r > 0.8
    if r < 0.2:
        return ("the torques do not follow the prior model's at all: check that tau holds the joint torques (not noise, "
                "not another log's), in the description's joint order")
    if alike and factor < -0.3:
        return f"the torques are about {factor:.2g} x the prior model's: their sign is flipped"
    for scale, unit in ((1e3, "mN*m"), (1e-3, "kN*m"), (1e6, "uN*m")):
        if alike and 0.3 * scale <= abs(factor) <= 3 * scale:
            return f"the torques are about {factor:.3g} x the prior model's: are they in {unit}? (tau must be in N*m)"
    return None


def _refuse_implausible(log_path, model, fit, err, links) -> None:
    """A fit no rigid robot explains is refused, not written (issue 29: sign-flipped, mN*m, swapped-column
    and pure-noise logs were identified with exit 0)."""
    from ..identify.log import LogError
    where = f"leg model {model.name}"
    if err["least squares"] > MAX_HELDOUT:
        raise LogError(log_path, "tau", f"the rigid-body model of {where} predicts the held-out torques only to "
                       f"{100 * err['least squares']:.1f} % RMS of their range (a bench log: <= 2 %)", _likely_cause(fit, model))
    if err["consistent"] > 2 * err["least squares"] + CONSISTENT_SLACK:
        raise LogError(log_path, "tau", f"no physically consistent parameters of {where} fit the log: "
                       f"{100 * err['consistent']:.2f} % held-out error against the unconstrained fit's "
                       f"{100 * err['least squares']:.2f} %", _likely_cause(fit, model))
    for k, (jt, value) in enumerate(zip(model.joints, links)):
        if not float(jt.link.mass) > 0:   # no prior to compare with
            continue
        ratio = value["mass"] / float(jt.link.mass)
        if not 1 / MASS_FACTOR <= ratio <= MASS_FACTOR:
            raise LogError(log_path, "tau", f"link {k + 1} of {where} comes out at {value['mass']:.4g} kg, {ratio:.3g} x "
                           f"the prior's {float(jt.link.mass):.4g} kg", _likely_cause(fit, model))


def _print_report(robot, report) -> None:
    print(f"hexgen identify: {robot.name}")
    for model, fit, pi_c, err in report:
        print(f"  leg model {model.name}: {fit.rows} rows, condition number {fit.condition:.3g}, cut-off {fit.cutoff_hz:.1f} Hz")
        print(f"    {'parameter':<8} {'prior':>12} {'least sq.':>12} {'rel. std':>9} {'consistent':>12}")
        for k, name in enumerate(fit.names):
            std = "unexcited" if name in fit.unobserved else f"{fit.rel_std[k]:.2f} %"
            flag = "  (near zero or poorly excited)" if name not in fit.unobserved and fit.rel_std[k] > MAX_REL_STD else ""
            print(f"    {name:<8} {fit.prior[k]:>12.5g} {fit.ols[k]:>12.5g} {std:>9} {pi_c[k]:>12.5g}{flag}")
        print("    held-out torque error (RMS / range): " + ", ".join(f"{k} {100 * v:.2f} %" for k, v in err.items()))

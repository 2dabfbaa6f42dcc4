"""`hexgen simulate`: a closed-loop walk of the generated controller, with its outputs and clean stops."""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from .common import progress, seconds, seed


def register(sub) -> None:
    p = sub.add_parser("simulate", help="closed-loop walk: the generated controller on the model or MuJoCo plant")
    p.add_argument("config", nargs="?", default="configs/hexapod_paper.toml", help="robot description (TOML)")
    p.add_argument("--scenario", default="configs/crawl_paper.toml",
                   help="walking scenario (TOML): a static gait (crawl_*.toml) or a dynamic one on the MPC (trot_*.toml)")
    p.add_argument("--plant", choices=("model", "mujoco"), default="mujoco")
    p.add_argument("--terrain", choices=("flat", "uneven", "steps", "step"), help="override the scenario's terrain")
    p.add_argument("--duration", type=seconds, help="override the scenario's duration (s)")
    p.add_argument("--seed", type=seed, help="override the scenario's seed (terrain, initial errors)")
    p.add_argument("-o", "--output", default="build/sim", help="output folder (default: build/sim)")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--animate", action="store_true", help="MuJoCo plant: also write walk.gif (off-screen OSMesa)")
    p.add_argument("--fps", type=seconds, default=10.0, help="animation frames per simulated second (default 10)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_simulate)


def cmd_simulate(args) -> int:
    if args.animate:
        os.environ.setdefault("MUJOCO_GL", "osmesa")   # off-screen rendering; must be set before mujoco loads
    from ..description.dynamic_scenario import is_dynamic_scenario
    if is_dynamic_scenario(args.scenario):
        return _simulate_dynamic(args)
    from ..description import DescriptionError, load_robot
    from ..description.scenario import check_scenario, load_scenario
    from ..simulate import simulate
    from ..simulate.metrics import check_targets, format_summary
    from ..simulate.output import write_run
    from ..simulate.setup import PlanError
    say = progress(args.quiet)
    robot = load_robot(args.config)
    scenario = load_scenario(args.scenario).with_overrides(terrain=args.terrain, duration=args.duration, seed=args.seed)
    check_scenario(scenario)
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        from ..emit.writer import OutputFolderError
        raise OutputFolderError(f"-o {out} is a file; pass a folder for the run's log, summary and plots")
    before = set(os.listdir(out)) if out.is_dir() else None
    try:
        result = simulate(robot, scenario, args.plant, out, say=say, quiet=args.quiet,
                          animate_fps=args.fps if args.animate else 0.0)
    except PlanError as e:
        _remove_what_this_run_made(out, before)
        print(f"hexgen: the plan cannot be followed: {e} (nothing written)", file=sys.stderr)
        return 4
    except DescriptionError:   # a gait that does not fit the robot: found once its feet are known
        _remove_what_this_run_made(out, before)
        raise
    say(f"writing log, summary{'' if args.no_plots else ' and plots'} to {out}")
    summary = write_run(result, out, make_plots=not args.no_plots)
    print(f"hexgen simulate: {robot.name}, {args.plant} plant, {scenario.terrain} terrain, seed {scenario.seed}")
    targets = check_targets(summary["metrics"]) if args.plant == "mujoco" else []
    print(format_summary(result.outcome, result.message, summary["metrics"], targets))
    print(f"files in {out}: summary.json, log.npz, log.csv" + ("" if args.no_plots else ", *.png")
          + (", walk.gif" if result.frames else (f" (animation {result.info['animation']})" if args.animate else "")))
    if result.outcome != "completed":
        return 5
    missed = [row["target"] for row in targets if row["met"] is False]
    if missed:   # a walk that completes but leans, lags or slips is not a success (exit 6, the log kept)
        print(f"hexgen simulate: the walk completed but missed {len(missed)} of its targets: {'; '.join(missed)}",
              file=sys.stderr)
        return 6
    return 0


def _simulate_dynamic(args) -> int:
    """A trot, pace or bound on the generated MPC (hexgen.locomotion), MuJoCo only."""
    from ..description import load_robot
    from ..description.dynamic_scenario import check_dynamic_scenario, load_dynamic_scenario
    from ..description.errors import DescriptionError
    from ..locomotion.metrics import format_summary
    from ..locomotion.output import write_dynamic_run
    from ..locomotion.run import run_dynamic
    say = progress(args.quiet)
    robot = load_robot(args.config)
    scenario = load_dynamic_scenario(args.scenario).with_overrides(terrain=args.terrain, duration=args.duration,
                                                                   seed=args.seed)
    check_dynamic_scenario(scenario)
    if args.plant != "mujoco":
        raise DescriptionError(args.scenario, "gait.kind", f"a {scenario.gait} needs a simulated contact: the model plant "
                               "imposes the body's motion", "run it with --plant mujoco (the default)")
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        from ..emit.writer import OutputFolderError
        raise OutputFolderError(f"-o {out} is a file; pass a folder for the run's log, summary and plots")
    before = set(os.listdir(out)) if out.is_dir() else None
    try:
        result = run_dynamic(robot, scenario, out, say=say, animate_fps=args.fps if args.animate else 0.0)
    except (DescriptionError, ValueError):
        _remove_what_this_run_made(out, before)
        raise
    say(f"writing log, summary{'' if args.no_plots else ' and plots'} to {out}")
    summary = write_dynamic_run(result, out, make_plots=not args.no_plots)
    print(f"hexgen simulate: {robot.name}, {scenario.gait} on the MPC, mujoco plant, {scenario.terrain} terrain, "
          f"{result.info['real_time_factor']:.2f}x real time")
    if result.info.get("plant_note"):
        print(result.info["plant_note"])
    print(format_summary(result.outcome, result.message, summary["metrics"], summary["targets"]))
    print(f"files in {out}: summary.json, log.npz" + ("" if args.no_plots else ", velocity.png, gait.png, forces.png")
          + (", walk.gif" if result.frames else ""))
    if result.outcome != "completed":
        return 5
    missed = [row["target"] for row in summary["targets"] if row["met"] is False]
    if missed:   # a walk that completes but lags, sinks or slips is not a success (exit 6, the log kept)
        print(f"hexgen simulate: the {scenario.gait} completed but missed {len(missed)} of its targets: {'; '.join(missed)}",
              file=sys.stderr)
        return 6
    return 0


def _remove_what_this_run_made(out: Path, before: set | None) -> None:
    """A run stopped before its results: remove the entries it created in ``out`` (the controller it
    built, the plant's model), and ``out`` itself if the run created it; what was there stays."""
    if not out.is_dir():
        return
    for name in set(os.listdir(out)) - (before or set()):
        path = out / name
        shutil.rmtree(path) if path.is_dir() and not path.is_symlink() else path.unlink()
    if before is None and not os.listdir(out):
        out.rmdir()

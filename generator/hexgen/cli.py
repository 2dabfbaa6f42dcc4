"""hexgen command line: generate, build, verify, export, info (import and identify in their own modules)."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

from . import __version__
from .cli_simulate import cmd_simulate


def _int_in(lo: int, hi: int | None = None):
    """An argparse type: a whole number in [lo, hi] (hi None: no upper bound)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < lo:
            raise argparse.ArgumentTypeError(f"{value} is not positive: give at least {lo}" if lo == 1
                                             else f"{value} is below {lo}")
        if hi is not None and value > hi:
            raise argparse.ArgumentTypeError(f"{value} is outside {lo} .. {hi}")
        return value
    return parse


_positive_int = _int_in(1)
_seed = _int_in(0, 2**31 - 1)


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"{text} is not a positive, finite number of seconds")
    return value


# The optional extras a command may need, by the module that is missing.
EXTRAS = {"mujoco": "sim", "matplotlib": "sim", "PIL": "sim", "qpsolvers": "verify", "quadprog": "verify",
          "daqp": "verify", "clarabel": "verify", "osqp": "verify", "pinocchio": "verify", "yourdfpy": "urdf",
          "lxml": "urdf"}


def _progress(quiet: bool):
    t0 = time.perf_counter()

    def say(msg: str):
        if not quiet:
            print(f"[{time.perf_counter() - t0:6.2f}s] {msg}", file=sys.stderr, flush=True)
    return say


def cmd_generate(args) -> int:
    from .description import load_robot
    from .emit.generate import generate
    from .emit.writer import write_tree
    say = _progress(args.quiet)
    robot = load_robot(args.config)
    say(f"loaded {args.config}: {robot.num_legs} legs x {robot.leg_dof} joints")
    result = generate(robot, say, precision=args.precision, robot_regressor=args.robot_regressor,
                      grouped=not args.standard_parameters)
    out = write_tree(result.files, args.output)
    total_ops = sum(k.ops.total for k in result.kernels)
    say(f"wrote {len(result.files)} files to {out} ({len(result.kernels)} kernels, {total_ops} ops in all; "
        f"symbolic {result.seconds_symbolic:.2f} s, emit {result.seconds_emit:.2f} s)")
    if out.kept:
        print(f"hexgen: kept what hexgen did not write in {out}: {', '.join(out.kept)}", file=sys.stderr)
    return 0


def cmd_build(args) -> int:
    from .build import build_host
    say = _progress(args.quiet)
    out = args.output or str(Path(args.generated) / "build")
    say(f"compiling {args.generated} with c_runtime -> {out}")
    so = build_host(args.generated, out, cc=args.cc, opt=args.opt)
    say(f"built {so} and {Path(so).with_suffix('.a')}")
    return 0


def cmd_verify(args) -> int:
    from .build import build_host
    from .check.verify import format_table, verify
    from .description import load_robot
    from .emit.generate import generate
    from .emit.writer import write_tree
    from .runtime import HexgenLibrary
    say = _progress(args.quiet)
    robot = load_robot(args.config)
    with tempfile.TemporaryDirectory(prefix="hexgen-verify-") as tmp:
        gen = args.generated
        if gen is None:
            gen = os.path.join(tmp, "generated")
            say(f"generating {robot.name} ({args.precision}) into a temporary folder")
            write_tree(generate(robot, say, precision=args.precision).files, gen)
        if args.library:
            so = args.library
        else:
            say("building")
            so = build_host(gen, os.path.join(tmp, "build"))
        lib = HexgenLibrary(so, os.path.join(gen, "hexgen.json"))
        results = verify(robot, lib, samples=args.samples, seed=args.seed, use_mujoco=not args.no_mujoco, progress=say)
    print(f"hexgen verify: {robot.name} ({robot.num_legs} legs x {robot.leg_dof} joints), {lib.precision} build, seed {args.seed}"
          + (" -- float error budget against the double references" if lib.precision == "float" else ""))
    print(format_table(results))
    if args.json:
        Path(args.json).write_text(json.dumps([r.as_dict() for r in results], indent=2) + "\n")
    failed = [r for r in results if not r.passed and not r.skipped]
    return 1 if failed else 0


def write_file_atomically(path: Path, text: str, flag: str) -> None:
    """Write one file through a hidden temporary beside it; a clear error (and nothing left) otherwise."""
    from .emit.writer import OutputFolderError
    path = Path(path)
    if path.is_dir():
        raise OutputFolderError(f"{flag} {path} is a folder; pass a file name, e.g. {path / 'robot.xml'}")
    if not path.parent.is_dir():
        raise OutputFolderError(f"{flag} {path}: the folder {path.parent} does not exist; create it first")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.hexgen-tmp-", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        # mkstemp makes the file 0600: give it the mode a plain open() would (the umask's), or the old file's
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, path.stat().st_mode & 0o7777 if path.exists() else 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def cmd_export(args) -> int:
    from .description import load_robot
    from .emit.writer import refuse_overwriting_inputs
    from .export import robot_to_mjcf, robot_to_urdf
    refuse_overwriting_inputs(args.output, {"robot description": args.config})
    robot = load_robot(args.config)
    text = robot_to_urdf(robot) if args.format == "urdf" else robot_to_mjcf(robot, fixed_base=args.fixed_base)
    out = Path(args.output)
    write_file_atomically(out, text, "-o")
    print(f"wrote {args.format.upper()} of {robot.name} to {out}", file=sys.stderr)
    return 0


def cmd_firmware(args) -> int:
    from .build import firmware
    from .build.cross import TARGETS
    from .build.firmware_markdown import markdown
    from .description import load_robot
    say = _progress(args.quiet)
    robot = load_robot(args.config)
    folder = Path(args.output)
    from .build.host import make_unsafe
    if make_unsafe(folder.resolve()):
        from .emit.writer import OutputFolderError
        raise OutputFolderError(f"-o {folder}: the cross toolchains (make, ld map files) cannot take blanks or any of "
                                "': # $ % = ;' in the path; pass a plain one, e.g. -o build/firmware")
    if args.action == "fuzz":
        res = firmware.fuzz(robot, folder, args.seconds, say)
        print(f"hexgen firmware fuzz: {res['executions']} executions in {res['seconds']} s, "
              f"{'CRASH' if res['crashed'] else 'no crash'}")
        if res["crashed"]:
            print(res["log_tail"])
        return 1 if res["crashed"] else 0
    if args.action == "test":
        targets = args.target or list(TARGETS)
        _, reports = firmware.run_targets(robot, folder, targets, say)
        for name, rep in reports.items():
            print(f"{name}: {'PASS' if rep.passed else 'FAIL'}")
            for fn, v in rep.functions.items():
                print(f"  {fn:<24} vectors {v['vectors']:>3}  max error {v['max_error']:.2e} (tol {v['tolerance']:.0e})  "
                      f"vs host {v['max_host_diff']:.2e}  {'ok' if v['passed'] else 'FAIL'}")
        return 0 if all(r.passed for r in reports.values()) else 1
    result = firmware.report(robot, folder, say, fuzz_seconds=args.seconds)
    doc = Path(args.doc) if args.doc else folder / "firmware.md"   # inside -o unless asked otherwise
    write_file_atomically(doc, markdown(result, args.config, str(Path(args.output) / "report.json")), "--doc")
    for row in result["figures"]:
        print(f"[{'met ' if row['met'] else 'MISS'}] {row['figure']}: {row['value']} (limit {row['limit']})")
    print(f"wrote {folder / 'report.json'} and {doc}")
    ok = all(t["passed"] for t in result["targets"].values()) and not result.get("fuzz", {}).get("crashed")
    return 0 if ok else 1


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="hexgen", description="Symbolic model generator for legged robots.")
    parser.add_argument("--version", action="version", version=f"hexgen {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("generate", help="derive the model and write the C sources")
    p.add_argument("config", help="robot description (TOML, or a URDF imported on the fly)")
    p.add_argument("-o", "--output", required=True, help="output folder (created or replaced as a whole)")
    p.add_argument("--precision", choices=("double", "float"), default="double",
                   help="type of hx_real: float for single-precision FPUs (default: double)")
    p.add_argument("--robot-regressor", action="store_true",
                   help="also hx_robot_regressor, the full robot's base regressor for identifying the trunk "
                        "(thousands of operations: compiling it takes seconds)")
    p.add_argument("--standard-parameters", action="store_true",
                   help="derive the dynamics from the description's standard inertial parameters instead of "
                        "the base parameters (same results, more operations: the textbook model)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_generate)

    p = sub.add_parser("build", help="compile a generated folder into libhexgen.a and libhexgen.so")
    p.add_argument("generated", help="folder written by `hexgen generate`")
    p.add_argument("-o", "--output", help="build folder (default: GENERATED/build)")
    p.add_argument("--cc", help="C compiler (default: cc)")
    p.add_argument("--opt", default="-O2", help="optimisation flags (default: -O2)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_build)

    p = sub.add_parser("verify", help="generate, build and check the C against independent references")
    p.add_argument("config", help="robot description (TOML, or a URDF imported on the fly)")
    p.add_argument("--generated", help="verify this already generated folder instead of regenerating")
    p.add_argument("--library", help="with --generated: load this built libhexgen.so instead of building one "
                                     "(e.g. a sanitizer build)")
    p.add_argument("--samples", type=_positive_int, default=100, help="random states per leg and check (default: 100)")
    p.add_argument("--seed", type=_seed, default=0)
    p.add_argument("--no-mujoco", action="store_true", help="skip the MuJoCo reference")
    p.add_argument("--precision", choices=("double", "float"), default="double",
                   help="float: verify a single-precision build against the double references (its error budget)")
    p.add_argument("--json", help="also write the results as JSON to this file")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_verify)

    p = sub.add_parser("export", help="write the robot as URDF or MJCF")
    p.add_argument("config")
    p.add_argument("--format", choices=("urdf", "mjcf"), required=True)
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--fixed-base", action="store_true", help="MJCF: weld the platform to the world")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("simulate", help="closed-loop walk: the generated controller on the model or MuJoCo plant")
    p.add_argument("config", nargs="?", default="configs/hexapod_paper.toml", help="robot description (TOML)")
    p.add_argument("--scenario", default="configs/crawl_paper.toml", help="walking scenario (TOML)")
    p.add_argument("--plant", choices=("model", "mujoco"), default="mujoco")
    p.add_argument("--terrain", choices=("flat", "uneven", "steps", "step"), help="override the scenario's terrain")
    p.add_argument("--duration", type=_seconds, help="override the scenario's duration (s)")
    p.add_argument("--seed", type=_seed, help="override the scenario's seed (terrain, initial errors)")
    p.add_argument("-o", "--output", default="build/sim", help="output folder (default: build/sim)")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--animate", action="store_true", help="MuJoCo plant: also write walk.gif (off-screen OSMesa)")
    p.add_argument("--fps", type=_seconds, default=10.0, help="animation frames per simulated second (default 10)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=lambda a: cmd_simulate(a, _progress))

    p = sub.add_parser("firmware", help="cross builds for Cortex-M / aarch64 run in QEMU, reports, fuzzing")
    p.add_argument("action", choices=("test", "report", "fuzz"))
    p.add_argument("config", nargs="?", default="configs/hexapod_paper.toml")
    p.add_argument("--target", action="append", help="test only these targets (repeatable; default: all)")
    p.add_argument("-o", "--output", default="build/firmware")
    p.add_argument("--doc", help="report: where to write the Markdown report (default: OUTPUT/firmware.md)")
    p.add_argument("--seconds", type=_positive_int, default=20, help="fuzz (and report's fuzz run): duration (default 20 s)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_firmware)

    from .cli_import import register
    register(sub, write_file_atomically)
    from .cli_identify import register as register_identify
    register_identify(sub)

    from .cli_info import register as register_info
    register_info(sub)

    args = parser.parse_args(argv)
    from .build import BuildError
    from .description import DescriptionError
    from .emit.writer import OutputFolderError
    try:
        return args.func(args)
    except DescriptionError as e:
        kind = "scenario" if e.path.endswith(str(getattr(args, "scenario", None) or "\0")) else \
            "log" if e.path == str(getattr(args, "log", None)) else "robot description"
        print(f"hexgen: error in {kind}\n{e}", file=sys.stderr)
        return 2
    except OutputFolderError as e:
        print(f"hexgen: {e}", file=sys.stderr)
        return 2
    except BuildError as e:
        print(f"hexgen: {e}", file=sys.stderr)
        return 3
    except ModuleNotFoundError as e:
        extra = EXTRAS.get((e.name or "").split(".")[0])
        fix = f"pip install 'hexgen[{extra}]'" if extra else f"pip install {e.name}"
        print(f"hexgen {args.command}: needs the Python package {e.name!r}, which is not installed; {fix}", file=sys.stderr)
        return 2
    except OSError as e:
        where = f" {e.filename}" if getattr(e, "filename", None) else ""
        print(f"hexgen {args.command}: cannot use{where}: {e.strerror or e}; check the path and its permissions",
              file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("hexgen: interrupted", file=sys.stderr)
        return 130
    except Exception as e:   # the last resort: one line, never a traceback (HEXGEN_TRACEBACK=1 shows it)
        if os.environ.get("HEXGEN_TRACEBACK"):
            raise
        print(f"hexgen {args.command}: internal error ({type(e).__name__}: {e}); please report it with the command "
              "and its input (HEXGEN_TRACEBACK=1 shows where)", file=sys.stderr)
        return 70


if __name__ == "__main__":
    sys.exit(main())

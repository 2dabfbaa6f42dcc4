"""`hexgen firmware test|report|fuzz`: cross builds for Cortex-M and aarch64 run in QEMU, reports, fuzzing."""

from __future__ import annotations

from pathlib import Path

from .common import positive_int, progress, write_file_atomically


def register(sub) -> None:
    p = sub.add_parser("firmware", help="cross builds for Cortex-M / aarch64 run in QEMU, reports, fuzzing")
    p.add_argument("action", choices=("test", "report", "fuzz"))
    p.add_argument("config", nargs="?", default="configs/hexapod_paper.toml")
    p.add_argument("--target", action="append", help="test only these targets (repeatable; default: all)")
    p.add_argument("-o", "--output", default="build/firmware")
    p.add_argument("--doc", help="report: where to write the Markdown report (default: OUTPUT/firmware.md)")
    p.add_argument("--seconds", type=positive_int, default=20, help="fuzz (and report's fuzz run): duration (default 20 s)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_firmware)


def cmd_firmware(args) -> int:
    from ..toolchain import firmware
    from ..toolchain.cross import TARGETS
    from ..toolchain.firmware_markdown import markdown
    from ..description import load_robot
    say = progress(args.quiet)
    robot = load_robot(args.config)
    folder = Path(args.output)
    from ..toolchain.host import make_unsafe
    if make_unsafe(folder.resolve()):
        from ..emit.writer import OutputFolderError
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

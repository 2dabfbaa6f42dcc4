"""`hexgen build`: compile a generated folder into libhexgen.a and libhexgen.so."""

from __future__ import annotations

from pathlib import Path

from .common import progress


def register(sub) -> None:
    p = sub.add_parser("build", help="compile a generated folder into libhexgen.a and libhexgen.so")
    p.add_argument("generated", help="folder written by `hexgen generate`")
    p.add_argument("-o", "--output", help="build folder (default: GENERATED/build)")
    p.add_argument("--cc", help="C compiler (default: cc)")
    p.add_argument("--opt", default="-O2", help="optimisation flags (default: -O2)")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(func=cmd_build)


def cmd_build(args) -> int:
    from ..toolchain import build_host
    say = progress(args.quiet)
    out = args.output or str(Path(args.generated) / "build")
    say(f"compiling {args.generated} with c_runtime -> {out}")
    so = build_host(args.generated, out, cc=args.cc, opt=args.opt)
    say(f"built {so} and {Path(so).with_suffix('.a')}")
    return 0

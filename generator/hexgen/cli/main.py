"""hexgen's command line: one entry point; each command's parser and work in its own module of this package,
the one-line error for every failure here."""

from __future__ import annotations

import argparse
import os
import sys

from .. import __version__
from . import build, export, firmware, generate, identify, import_urdf, info, simulate, verify
from .common import EXTRAS

COMMANDS = (generate, build, verify, export, simulate, firmware, import_urdf, identify, info)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="hexgen", description="Symbolic model generator for legged robots.")
    parser.add_argument("--version", action="version", version=f"hexgen {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.register(sub)

    args = parser.parse_args(argv)
    from ..toolchain import BuildError
    from ..description import DescriptionError
    from ..emit.writer import OutputFolderError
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

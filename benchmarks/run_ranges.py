"""What dynamics_ranges.py and fdp_ranges.py share: a min-max span of one figure over runs, and the
command line that reads the runs' record files and prints a Markdown table."""

from __future__ import annotations

import json
import sys
from pathlib import Path


def span(values, fmt: str = "{:.2f}", suffix: str = "") -> str:
    """'lo–hi' of the values as formatted (one value when both ends print the same), then suffix."""
    a, b = fmt.format(min(values)), fmt.format(max(values))
    return (a if a == b else f"{a}–{b}") + suffix


def main(ranges, doc: str) -> int:
    """RUN.json files from argv -> ranges(list of runs' records) -> the printed lines."""
    if len(sys.argv) < 2:
        print(doc, file=sys.stderr)
        return 2
    print("\n".join(ranges([json.loads(Path(p).read_text()) for p in sys.argv[1:]])))
    return 0

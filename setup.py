"""The package list, found rather than written (the rest of the metadata is in pyproject.toml).

Every Python package under generator/ ships, so a new stage package cannot be left out of a plain
`pip install` again (issue 29: hexgen.identify was); the templates and the C runtime, which live at
the top of the repository, ship as the data packages pyproject.toml's package-dir maps.
"""

from setuptools import find_packages, setup

DATA_PACKAGES = ["hexgen.templates", "hexgen.c_runtime", "hexgen.c_runtime.firmware",
                 "hexgen.c_runtime.firmware.fuzz_regressions"]

setup(packages=find_packages("generator", include=["hexgen", "hexgen.*"]) + DATA_PACKAGES)

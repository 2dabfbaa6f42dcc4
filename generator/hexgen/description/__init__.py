"""Robot description: TOML file -> validated, typed model (no SymPy, no CasADi here)."""

from .errors import DescriptionError
from .model import Body, Joint, Leg, LegModel, Link, MdhRow, Mount, Robot
from .loader import load_toml_robot


def load_robot(path) -> Robot:
    """Load and validate a robot description: TOML, or a URDF imported on the fly (description.urdf.importer,
    which builds on the TOML loader). Raises DescriptionError on any problem."""
    from pathlib import Path
    if Path(path).suffix.lower() == ".urdf":
        from .urdf.importer import import_urdf
        return import_urdf(path).robot
    return load_toml_robot(path)

__all__ = [
    "Body", "DescriptionError", "Joint", "Leg", "LegModel", "Link", "MdhRow", "Mount", "Robot", "load_robot",
]

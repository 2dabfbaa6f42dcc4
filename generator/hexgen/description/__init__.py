"""Robot description: a TOML file (or a URDF, imported on the fly) -> validated, typed model (no SymPy, no
CasADi here). Layers: errors, units, model <- loader (TOML) <- urdf.importer (builds on the loader)."""

from pathlib import Path

from .errors import DescriptionError
from .loader import load_toml_robot
from .model import Body, Joint, Leg, LegModel, Link, MdhRow, Mount, Robot


def load_robot(path) -> Robot:
    """Load and validate a robot description: TOML, or a URDF imported on the fly (description.urdf.importer,
    which builds on the TOML loader). Raises DescriptionError on any problem."""
    if Path(path).suffix.lower() == ".urdf":
        from .urdf.importer import import_urdf
        return import_urdf(path).robot
    return load_toml_robot(path)


__all__ = [
    "Body", "DescriptionError", "Joint", "Leg", "LegModel", "Link", "MdhRow", "Mount", "Robot", "load_robot",
]

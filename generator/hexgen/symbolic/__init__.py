"""Symbolic stage (SymPy): MDH kinematics, Newton-Euler, kinetic energy, platform equilibrium, IK.

Everything here is built as straight-line programs of intermediate symbols (see program.py) so that
expression size grows linearly with the number of joints, and ends in plain SymbolicFunction objects
(functions.py) that the emit stage turns into C.

Layers, each module importing only from the layers before it (tests/test_layout.py checks that no import
circle exists, imports inside functions included):
  1. program, mdh, ports           -- straight-line programs, MDH algebra, the ports handed to emit
  2. kinematics, ik                -- frames, contact point, Jacobian; closed-form IK
  3. inertias                      -- the description's standard link and platform parameters
  4. newton_euler, energy          -- leg dynamics by Newton-Euler and from the kinetic energy
     platform                      -- the full robot: platform equilibrium on the legs' Newton-Euler
  5. regressor -> base_parameters -> robot_regressor   -- tau = Y pi and its grouping (fixed and floating base)
  6. base_inertias                 -- the base parameters in their standard places (the kernels' default)
  7. functions                     -- the catalogue of every generated function
"""

from .functions import SymbolicFunction, robot_functions

__all__ = ["SymbolicFunction", "robot_functions"]

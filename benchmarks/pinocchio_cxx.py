"""How the C++ benchmark harnesses compile against Pinocchio: one place for both (dynamics_bench,
urdf_speed)."""

from __future__ import annotations

from pathlib import Path

# Everything timed is compiled alike: -O3 -march=native with contraction into FMAs (docs/benchmarks.md).
CXX = ["g++", "-std=c++17", "-O3", "-march=native", "-ffp-contract=fast", "-DNDEBUG", "-w"]
# Pinocchio compiled header-only here; its own CMake config adds these Boost.MPL limits.
DEFINES = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
           "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]


def cmeel_prefix() -> Path:
    """The pin wheel keeps its C++ headers and libraries under cmeel.prefix."""
    import pinocchio
    path = Path(pinocchio.__file__).resolve()
    while path.name != "cmeel.prefix":
        path = path.parent
    return path


def compile_flags() -> list[str]:
    cmeel = cmeel_prefix()
    return [*CXX, *DEFINES, f"-I{cmeel / 'include'}", f"-I{cmeel / 'include' / 'eigen3'}"]


def link_flags() -> list[str]:
    cmeel = cmeel_prefix()
    return [f"-L{cmeel / 'lib'}", "-lpinocchio_default", "-lboost_serialization", f"-Wl,-rpath,{cmeel / 'lib'}"]

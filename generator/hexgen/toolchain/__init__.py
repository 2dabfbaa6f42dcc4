"""Build stage: compile a generated folder with c_runtime into static and shared libraries."""

from .host import BuildError, build_host, runtime_dir

__all__ = ["BuildError", "build_host", "runtime_dir"]

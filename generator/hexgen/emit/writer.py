"""Write a set of files into a folder all at once: into a temporary sibling first, then swapped into place.

Guarantees (docs/conventions.md, "Output folders"):
- Nothing is half-written: the new files are complete in a hidden sibling `.NAME.hexgen-tmp-*` before
  the folder is replaced; on any failure that sibling is removed and the target is unchanged.
- The old folder survives until the new one is in place: on Linux the two are exchanged in one atomic
  renameat2(RENAME_EXCHANGE); elsewhere by two renames, and a run killed between them leaves the old
  folder as `.NAME.hexgen-old-*`, which the next run puts back before anything else.
- Stale hidden siblings of killed runs are removed by the next run into the same folder.
- Nothing of the user's is lost: a non-empty target that hexgen did not write (no hexgen.json) is
  refused; in a folder hexgen wrote, every entry its manifest does not list (notes, a build/ folder)
  is copied into the new folder and named in `WriteResult.kept`.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import errno
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

from .render import MANIFEST


class OutputFolderError(RuntimeError):
    pass


def refuse_overwriting_inputs(output, inputs: dict[str, object], flag: str = "-o") -> None:
    """Raise OutputFolderError when ``output`` is one of the command's ``inputs`` ({what: path}) however it is
    spelled (relative, absolute, through a link): writing the output would replace the input."""
    out = Path(output)
    if not out.exists():
        return
    for what, path in inputs.items():
        if path is not None and Path(path).exists() and os.path.samefile(out, path):
            raise OutputFolderError(f"{flag} {out} is the {what} itself: writing there would replace it (nothing "
                                    f"was written); pass another name, e.g. {flag} {out.with_name(out.stem + '_out' + out.suffix)}")


class WrittenFolder(type(Path())):
    """The folder written (a Path), with `kept`: the user's entries carried over from the old folder."""
    kept: tuple[str, ...] = ()


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two paths (Linux renameat2 RENAME_EXCHANGE); False where that is not available."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    if ctypes.get_errno() in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
        return False
    raise OSError(ctypes.get_errno(), os.strerror(ctypes.get_errno()), str(b))


def _recover(out: Path) -> None:
    """Undo what a killed earlier run left: put back an old folder whose replacement never arrived,
    then remove the hidden temporaries."""
    olds = sorted(out.parent.glob(f".{out.name}.hexgen-old-*"))
    if not out.exists() and olds:
        os.rename(olds[-1], out)
        olds = olds[:-1]
    for stale in olds + sorted(out.parent.glob(f".{out.name}.hexgen-tmp-*")):
        shutil.rmtree(stale, ignore_errors=True)


def _remove_old_copy(path: Path) -> None:
    """Remove the replaced folder, making read-only parts writable first (a user's read-only folder); what
    still cannot go is named once (the next write removes it: _recover)."""
    def writable_and_retry(func, name, _):
        try:
            os.chmod(os.path.dirname(name) or ".", 0o700)
            os.chmod(name, 0o700)
            func(name)
        except OSError:
            pass
    shutil.rmtree(path, onerror=writable_and_retry)
    if path.exists():
        print(f"hexgen: the replaced copy {path} could not be removed; the next write there removes it",
              file=sys.stderr)


def _user_entries(out: Path) -> list[str]:
    """Entries of a hexgen-written folder that its manifest does not list."""
    try:
        listed = set(json.loads((out / MANIFEST).read_text(encoding="utf-8")).get("files", [])) | {MANIFEST}
    except (OSError, ValueError, AttributeError):
        listed = {MANIFEST}
    return sorted(e.name for e in out.iterdir() if e.name not in listed)


def write_tree(files: dict[str, str], out_dir: str | Path) -> WrittenFolder:
    out = Path(out_dir).absolute()
    if out.parent.exists() and not out.parent.is_dir():
        raise OutputFolderError(f"{out.parent} is a file, so {out} cannot be a folder; pass a folder path")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        _recover(out)
    except OSError as e:
        raise OutputFolderError(f"cannot prepare {out.parent}: {e.strerror}; pass a folder you can write") from None
    if out.exists():
        if not out.is_dir():
            raise OutputFolderError(f"{out} exists and is not a folder; pass a new or empty folder")
        if any(out.iterdir()) and not (out / MANIFEST).exists():
            raise OutputFolderError(f"{out} is not empty and was not written by hexgen (no {MANIFEST}); "
                                    "pass a new or empty folder so that nothing of yours is replaced")
    kept = [name for name in _user_entries(out) if name not in files] if out.exists() else []
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.hexgen-tmp-", dir=out.parent))
    except OSError as e:
        raise OutputFolderError(f"cannot write in {out.parent}: {e.strerror}; pass a folder you can write") from None
    try:
        for name, text in files.items():
            with open(tmp / name, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(text)
        for name in kept:
            src = out / name
            if src.is_dir() and not src.is_symlink():
                shutil.copytree(src, tmp / name, symlinks=True)
            else:
                shutil.copy2(src, tmp / name, follow_symlinks=False)
        os.chmod(tmp, 0o755)
        old = None
        if not out.exists():
            os.rename(tmp, out)
        elif _exchange(tmp, out):
            old = tmp                   # tmp now holds the old folder
        else:
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.hexgen-old-", dir=out.parent))
            os.rmdir(old)
            os.rename(out, old)
            os.rename(tmp, out)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        raise OutputFolderError(f"cannot write {out}: {e.strerror}; nothing was changed there") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:   # the new folder is in place: removing the old copy is no longer part of the write
        _remove_old_copy(old)
    result = WrittenFolder(out)
    result.kept = tuple(kept)
    return result

"""Atomic output files: a file is either written completely or not changed at all.

``atomic_path(path)`` yields a temporary name in the same folder; when the block ends
normally the temporary file replaces ``path`` (``os.replace``: atomic on POSIX and Windows
within one file system), and when it raises, also on Ctrl-C (KeyboardInterrupt), the
temporary file is removed and ``path`` stays as it was. Readers never see a cut-short CSV
that ends on a complete line and looks valid.
"""
from __future__ import annotations

import contextlib
import os
import uuid
from pathlib import Path
from typing import Iterator


def temp_name(path: Path) -> Path:
    """A hidden name beside ``path`` (same folder, so that the rename stays atomic)."""
    return path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yields where to write ``path``'s new contents (see the module's docstring); creates
    the folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_name(path)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def write_text_atomic(path: str | Path, text: str) -> Path:
    """``Path.write_text`` that never leaves a partial file."""
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return path


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return path

"""Atomic output: a file appears complete or not at all.

Every result is written to a temporary name beside its final one and moved into place
with ``os.replace`` only once it is whole, so a killed run or job never leaves a file
that looks finished (Snakemake then redoes the job).
"""
from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path


def partial_path(path, keep_suffix: bool = False) -> Path:
    """The temporary name of ``path``: ``NAME.partial``, or ``STEM.partial.SUFFIX`` where
    the writer infers the format from the suffix (matplotlib)."""
    path = Path(path)
    if keep_suffix:
        return path.with_name(path.stem + ".partial" + path.suffix)
    return path.with_name(path.name + ".partial")


@contextmanager
def atomic_path(path, keep_suffix: bool = False):
    """Yield the temporary path to write; on leaving the block without an error it
    replaces ``path``; on an error the temporary file is removed."""
    tmp = partial_path(path, keep_suffix)
    try:
        yield tmp
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    os.replace(tmp, path)


def write_text(path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (making its folder if needed)."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)

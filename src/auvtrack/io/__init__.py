"""Files: atomic writes, the output-folder lock, strict JSON and CSV, report blocks, a
sweep's append-only log.

Everything auvtrack writes goes through here, so a reader never sees half a
file (:func:`atomic_write`), two processes never write into one folder at once
(:class:`FolderLock`), JSON is strict (NaN becomes null) and CSV leaves
missing numbers empty, the same in every file.

This package is the lowest layer above the numerics (docs/design.md §1): it knows files,
not configs, figures or metrics. The folder of one run (config, figures, series, metrics)
is written by :func:`auvtrack.run_folder.write_run` in the runs layer, also
:func:`auvtrack.write_run`.
"""

from .atomic import (
    atomic_write,
    fsync_folder,
    save_figure,
    save_mat,
    save_npz,
    write_bytes,
    write_text,
)
from .blocks import fmt, render_html, render_markdown
from .caselog import CaseLog, LogRepair, is_final
from .lock import LOCK_NAME, FolderInUse, FolderLock
from .reading import NotReadable, read_regular
from .tables import csv_columns, csv_text, json_clean, write_csv, write_json

__all__ = [
    "atomic_write",
    "write_text",
    "write_bytes",
    "save_npz",
    "save_mat",
    "save_figure",
    "fsync_folder",
    "FolderLock",
    "FolderInUse",
    "LOCK_NAME",
    "json_clean",
    "write_json",
    "csv_text",
    "csv_columns",
    "write_csv",
    "CaseLog",
    "LogRepair",
    "is_final",
    "read_regular",
    "NotReadable",
    "render_markdown",
    "render_html",
    "fmt",
]

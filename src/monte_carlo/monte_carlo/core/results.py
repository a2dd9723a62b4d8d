"""A campaign's results on disk: one CSV row per finished run, appended and synced at once.

``results.csv`` gets one line per run the moment it finishes (flush + fsync), so a campaign killed
at any instant loses no finished run; at most the line being written is torn, and opening the
store again drops it. Every cell is one line (a list or mapping as JSON, a traceback's newlines
escaped as ``\\n``), so "ends with a newline" is what "complete" means. Each run's error series
goes to ``series/run_<index>.npz`` (written before its row, atomically), for the envelope figure.
A store holds an exclusive lock on ``.lock`` in its folder: two campaigns never write one file.
"""

from __future__ import annotations

import csv
import fcntl
import io
import json
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

RESULTS_FILE = 'results.csv'
SERIES_DIR = 'series'
LOCK_FILE = '.lock'


def _cell(value: Any) -> str:
    if value is None:
        return ''
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value)
    return str(value).replace('\\', '\\\\').replace('\n', '\\n')


def unescape(text: str) -> str:
    """A cell as it was before :func:`_cell` escaped its newlines."""
    return text.replace('\\n', '\n').replace('\\\\', '\\')


class ResultsStore:
    """Append-only rows of ``columns`` in ``out/results.csv`` (see the module docstring)."""

    def __init__(self, out: Path, columns: Sequence[str], resume: bool) -> None:
        """Open (``resume``) or create the store.

        :raises ValueError: a new campaign into a folder that has results, or a resumed one
            whose columns differ.
        """
        self.out = Path(out)
        self.columns = tuple(columns)
        self.path = self.out / RESULTS_FILE
        self.series_dir = self.out / SERIES_DIR
        self.rows: list[dict[str, str]] = []
        self.out.mkdir(parents=True, exist_ok=True)
        # One writer per folder: held until this process ends (also by SIGKILL).
        self._lock = (self.out / LOCK_FILE).open('w')
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            self._open(resume)
        except BlockingIOError:
            self._lock.close()
            raise ValueError(f'out: another campaign is running in {self.out}') from None
        except BaseException:
            self._lock.close()
            raise

    def _open(self, resume: bool) -> None:
        if self.path.exists():
            if not resume:
                raise ValueError(f'out: {self.out} already holds a campaign; pass --resume to '
                                 'continue it or choose another --out')
            self.rows = read_rows(self.path, repair=True)
            with self.path.open(newline='') as stream:
                header = tuple(next(csv.reader(stream)))
            if header != self.columns:
                raise ValueError(f'out: {self.path} has columns {", ".join(header)}; this '
                                 f'campaign writes {", ".join(self.columns)}')
        else:
            self._write_line(self.columns)

    def close(self) -> None:
        """Let another store open the folder (the end of the process does it too)."""
        self._lock.close()

    def done(self) -> set[int]:
        """Indices of the runs already in the file."""
        return {int(row['run']) for row in self.rows}

    def append(self, row: Mapping[str, Any]) -> None:
        """Save the row's ``series`` (if any), then append the row; durable on return."""
        row = dict(row)
        series = row.pop('series', None)
        if series is not None:
            self.series_dir.mkdir(exist_ok=True)
            path = self.series_dir / f'run_{int(row["run"]):05d}.npz'
            partial = path.with_suffix('.partial.npz')
            np.savez_compressed(partial, **{k: np.asarray(v) for k, v in series.items()})
            os.replace(partial, path)
        cells = [_cell(row.get(column)) for column in self.columns]
        self._write_line(cells)
        self.rows.append(dict(zip(self.columns, cells, strict=True)))

    def _write_line(self, cells: Sequence[str]) -> None:
        buffer = io.StringIO()
        csv.writer(buffer, lineterminator='\n').writerow(cells)
        with self.path.open('a', newline='') as stream:
            stream.write(buffer.getvalue())
            stream.flush()
            os.fsync(stream.fileno())


def read_rows(path: Path, repair: bool = False) -> list[dict[str, str]]:
    """The complete rows of a results file; a torn last line is ignored (``repair``: cut off).

    :raises ValueError: a malformed line other than the last.
    """
    data = path.read_bytes()
    complete = data[:data.rfind(b'\n') + 1]
    if repair and len(complete) != len(data):
        with path.open('r+b') as stream:
            stream.truncate(len(complete))
            os.fsync(stream.fileno())
    lines = complete.decode().splitlines()
    if not lines:
        return []
    header = next(csv.reader(lines[:1]))
    rows = []
    for number, cells in enumerate(csv.reader(lines[1:]), start=2):
        if len(cells) != len(header):
            raise ValueError(f'{path}: line {number} has {len(cells)} cells, expected '
                             f'{len(header)}')
        rows.append(dict(zip(header, cells, strict=True)))
    return rows

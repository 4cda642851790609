"""A sweep's results CSV: one row per run, appended and flushed as runs finish.

Columns: the swept fields (in ``--grid`` order), ``seed``, the figures of
:data:`~vs_drake.sweeps.run_point.METRIC_COLUMNS`, and ``scenario``, the whole
scenario of the run as JSON, so every row can be run again on its own.

Nothing finished is lost: a row is written in one piece and flushed before the next
is waited for, so Ctrl-C, a crash or ``kill -9`` leaves every completed row (at most a
torn last line, dropped on resume). Opening an existing file resumes it: its header
must be this sweep's, and a run whose scenario and seed are already in it is done.
When every run of the sweep is in the file, it is rewritten (atomically) in grid
order, so the same sweep gives the same file whatever the worker count or order —
but for ``wall_s``. While a sweep writes a file it holds a lock on it.
"""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path

from vs_drake.scenario import ScenarioError
from vs_drake.simulate import write_rows_atomically
from vs_drake.sweeps.plan import SweepPlan, SweepPoint

try:
    import fcntl
except ImportError:  # not on Windows: no lock there
    fcntl = None

__all__ = ["ResultsFile", "read_results", "SWEEP_COLUMNS_AFTER_FIELDS"]

SWEEP_COLUMNS_AFTER_FIELDS = "seed"  # the columns before it are the swept fields


class ResultsFile:
    """``with ResultsFile(path, plan) as results: results.pending(); results.append(...)``

    Raises :class:`ScenarioError` (a user's mistake, nothing written) when the file is
    another sweep's, is being written by another sweep, or is not a results CSV.
    """

    def __init__(self, path: str | Path, plan: SweepPlan):
        self.path = Path(path)
        self.plan = plan
        self._stream = None
        self._done: set[tuple[str, str]] = set()
        self.rows_before = 0  # rows already in the file when it was opened

    def __enter__(self) -> ResultsFile:
        if self.path.is_dir():
            raise ScenarioError(f"--out {str(self.path)!r}: is a folder")
        if not self.path.exists():
            write_rows_atomically(self.path, self.plan.columns, [])
        self._stream = self.path.open("r+", encoding="utf-8", newline="")
        try:
            self._lock()
            self._read_existing()
        except BaseException:
            self._stream.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self._stream.close()

    def pending(self) -> list[SweepPoint]:
        """The plan's runs not in the file yet, in plan order."""
        return [p for p in self.plan.points if p.key not in self._done]

    def append(self, point: SweepPoint, figures: dict) -> None:
        """Writes the run's row in one piece and flushes it."""
        values = {**dict(point.parameters), "seed": point.seed, **figures}
        values["scenario"] = point.scenario_json
        line = io.StringIO()
        csv.writer(line).writerow([_format(values[c]) for c in self.plan.columns])
        self._stream.write(line.getvalue())
        self._stream.flush()
        self._done.add(point.key)

    def finish(self) -> bool:
        """Rewrites the file in plan order if every run is in it; False if some are not."""
        if self.pending():
            return False
        self._stream.flush()
        self._stream.seek(0)
        header, *rows = list(csv.reader(self._stream))
        order = {point.key: i for i, point in enumerate(self.plan.points)}
        scenario, seed = header.index("scenario"), header.index("seed")
        rows.sort(key=lambda row: order.get((row[scenario], row[seed]), len(order)))
        write_rows_atomically(self.path, header, rows)  # sort is stable: others keep order
        return True

    # -- internals -------------------------------------------------------------------
    def _lock(self) -> None:
        if fcntl is None:
            return
        try:
            fcntl.flock(self._stream.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise ScenarioError(
                f"--out {str(self.path)!r}: another sweep is writing this file"
            ) from None

    def _read_existing(self) -> None:
        name = str(self.path)
        text = self._stream.read()
        complete = text[: text.rfind("\n") + 1]  # a line torn by a kill is dropped
        header, *rows = list(csv.reader(io.StringIO(complete))) or [[]]
        if tuple(header) != self.plan.columns:
            raise ScenarioError(
                f"--out {name!r}: holds something else than this sweep (columns"
                f" {','.join(header) or 'none'}; this sweep writes"
                f" {','.join(self.plan.columns)}); choose another --out"
            )
        by_parameters = {(p.parameters, str(p.seed)): p for p in self.plan.points}
        fields, columns = len(self.plan.fields), self.plan.columns
        for line, row in enumerate(rows, start=2):
            if len(row) != len(columns):
                raise ScenarioError(f"--out {name!r} line {line}: expected {len(columns)} cells")
            values = dict(zip(columns, row, strict=True))
            key = (values["scenario"], values["seed"])
            parameters = tuple(zip(self.plan.fields, row[:fields], strict=True))
            twin = by_parameters.get((parameters, values["seed"]))
            if twin is not None and twin.key != key:
                raise ScenarioError(
                    f"--out {name!r} line {line}: {twin.describe()} was run with another"
                    " scenario (another file or --set?); choose another --out"
                )
            self._done.add(key)
        self.rows_before = len(rows)
        if len(complete) < len(text):
            os.ftruncate(self._stream.fileno(), len(complete.encode("utf-8")))
        self._stream.seek(0, os.SEEK_END)


def read_results(path: str | Path) -> tuple[tuple[str, ...], list[dict]]:
    """(swept fields, rows as dicts of text) of a results CSV; ScenarioError if it is not one."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise ScenarioError(f"{str(path)!r}: cannot read ({error})") from None
    reader = csv.DictReader(io.StringIO(text))
    header = reader.fieldnames or []
    if SWEEP_COLUMNS_AFTER_FIELDS not in header or "scenario" not in header:
        raise ScenarioError(f"{str(path)!r}: not a sweep results file (columns {header})")
    rows = [row for row in reader if None not in row.values() and None not in row]
    return tuple(header[: header.index(SWEEP_COLUMNS_AFTER_FIELDS)]), rows


def _format(value) -> str:
    return repr(value) if isinstance(value, float) else str(value)  # repr round-trips

"""CSV tables: one reader with line-numbered errors, one writer.

Reading: `read_text` opens a file or says in one line why it cannot; `read_numeric_table`
reads a table of numbers under one of a few allowed headers (a pack, a stream);
`read_records` reads rows of named, typed columns (a sweep's ``results.csv``). Every error
names the file and the line (line 1 is the header), and a byte-order mark from a
spreadsheet export is ignored.

Writing: `write_csv` writes rows of named values, every float as its shortest round-trip
``repr``, atomically; `format_columns` is the fast path for columns of floats.
"""

from __future__ import annotations

import csv
import io as _io
import warnings
from collections.abc import Collection, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from porepack.errors import InputError
from porepack.io.atomic import PathLike, atomic_write_text

__all__ = ["format_columns", "read_numeric_table", "read_records", "read_text", "write_csv"]


# ------------------------------------------------------------------------------ reading


def read_text(path: Path, what: str, *, kind: str = "file") -> str:
    """The UTF-8 text of ``path``, or `InputError` naming ``what`` is wrong with it.

    ``kind`` names the file that a folder was given instead of (``"give the {kind}"``).
    """
    try:
        with open(path, encoding="utf-8", newline=None) as fh:
            text = fh.read()
    except FileNotFoundError:
        raise InputError(f"{what} {path} does not exist; check the path") from None
    except IsADirectoryError:
        raise InputError(f"{what} {path} is a folder, not a file; give the {kind}") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"{what} {path} is not UTF-8 text ({exc.reason})") from None
    except OSError as exc:
        raise InputError(f"cannot read {what} {path}: {exc.strerror}") from None
    return text.removeprefix("\ufeff")  # byte-order mark from spreadsheet exports


def _lines(path: Path, what: str) -> list[str]:
    lines = read_text(path, what).split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def read_numeric_table(path: Path, *, what: str, headers: Sequence[str]) -> tuple[str, np.ndarray]:
    """A CSV of finite numbers under one of the allowed ``headers``.

    Returns the header (fields stripped of blanks) and the ``(rows, columns)`` float
    table.

    Raises
    ------
    InputError
        For a missing, empty or non-UTF-8 file, another header, a blank, ragged or
        non-numeric row, NaN or inf; the message names the file and line.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "t.csv"
    >>> _ = p.write_text("x, r\\n1,2\\n")
    >>> read_numeric_table(p, what="table", headers=("x,r",))
    ('x,r', array([[1., 2.]]))
    """
    lines = _lines(path, what)
    if not lines:
        raise InputError(f"{path} is empty; {what} needs the header {' or '.join(headers)}")
    header = ",".join(f.strip() for f in lines[0].split(","))
    if header not in headers:
        raise InputError(
            f"{path}:1: header is {lines[0].strip()!r}, expected {' or '.join(map(repr, headers))}"
        )
    ncol = header.count(",") + 1
    body = lines[1:]
    if not body:
        return header, np.empty((0, ncol))
    try:
        with warnings.catch_warnings():
            # all-blank bodies warn "input contained no data"; the shape check reports them
            warnings.simplefilter("ignore")
            table = np.loadtxt(
                body, delimiter=",", dtype=np.float64, comments=None, ndmin=2, encoding=None
            )
    except ValueError:
        table = None
    if table is None or table.shape != (len(body), ncol):
        _diagnose_rows(path, body, ncol)
        raise InputError(f"{path}: malformed rows; expected {ncol} numbers a row")
    bad = ~np.isfinite(table)
    if bad.any():
        row, col = (int(v) for v in np.argwhere(bad)[0])
        name = header.split(",")[col]
        raise InputError(
            f"{path}:{row + 2}: {name} is {body[row].split(',')[col].strip()!r}; "
            "every value must be a finite number"
        )
    return header, table


def _diagnose_rows(path: Path, body: list[str], ncol: int) -> None:
    """Raise an `InputError` naming the first bad row of a numeric CSV body."""
    for i, line in enumerate(body):
        where = f"{path}:{i + 2}"
        if not line.strip():
            raise InputError(f"{where}: blank line; remove it (rows must be consecutive)")
        fields = line.split(",")
        if len(fields) != ncol:
            raise InputError(
                f"{where}: {len(fields)} values, expected {ncol} "
                "(the row is ragged or the file is truncated)"
            )
        for field in fields:
            try:
                float(field)
            except ValueError:
                raise InputError(f"{where}: {field.strip()!r} is not a number") from None


def read_records(
    path: Path,
    *,
    what: str,
    required: Sequence[str] = (),
    texts: Collection[str] = (),
    ints: Collection[str] = (),
    optional: Collection[str] = (),
) -> list[dict[str, Any]]:
    """Rows of a CSV with a header as dicts: ``texts`` columns as str, ``ints`` as int,
    every other column as float; an empty field of an ``optional`` column reads as None.

    Raises
    ------
    InputError
        For an unreadable file, a header without a ``required`` column, a row with a
        wrong number of fields or a value that is not a number (the message names file
        and line), or a file without rows.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "r.csv"
    >>> _ = p.write_text("law,seed,phi\\nnormal,3,0.25\\n")
    >>> read_records(p, what="results", texts={"law"}, ints={"seed"})
    [{'law': 'normal', 'seed': 3, 'phi': 0.25}]
    """
    reader = csv.reader(_lines(path, what))
    names = [name.strip() for name in next(reader, [])]
    missing = [c for c in required if c not in names]
    if missing:
        raise InputError(f"{path}: the header lacks the column {missing[0]!r}")
    rows: list[dict[str, Any]] = []
    for line, fields in enumerate(reader, start=2):
        if not fields:
            continue  # a blank line
        if len(fields) != len(names):
            raise InputError(f"{path}:{line}: the row has a wrong number of fields")
        row: dict[str, Any] = {}
        for key, value in zip(names, fields, strict=True):
            if key in optional and not value.strip():
                row[key] = None
                continue
            try:
                row[key] = value if key in texts else int(value) if key in ints else float(value)
            except ValueError:
                raise InputError(f"{path}:{line}: {key} = {value!r} is not a number") from None
        rows.append(row)
    if not rows:
        raise InputError(f"{path} holds no {what} rows")
    return rows


# ------------------------------------------------------------------------------ writing


def _cell(value: Any) -> Any:
    if isinstance(value, float | np.floating):
        return repr(float(value))  # shortest string that reads back to the same double
    if isinstance(value, np.integer):
        return int(value)
    return value


def write_csv(
    path: PathLike,
    rows: Iterable[Mapping[str, Any]],
    *,
    columns: Sequence[str] | None = None,
) -> int:
    """Write ``rows`` as CSV under the header ``columns`` (default: every key, in order of
    appearance), atomically; return the number of rows.

    Floats (numpy's too) are written as their round-trip ``repr``, None and missing
    values as empty fields, lines end in ``"\\n"``.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "w.csv"
    >>> write_csv(p, [{"a": 0.1, "b": None}, {"a": 2}])
    2
    >>> p.read_text()
    'a,b\\n0.1,\\n2,\\n'
    """
    records = list(rows)
    fields = (
        list(columns)
        if columns is not None
        else list(dict.fromkeys(key for row in records for key in row))
    )
    buffer = _io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fields, lineterminator="\n", restval="")
    writer.writeheader()
    for row in records:
        writer.writerow({key: _cell(value) for key, value in row.items()})
    atomic_write_text(path, buffer.getvalue())
    return len(records)


def format_columns(header: str, columns: Iterable[np.ndarray]) -> str:
    """CSV text of columns under ``header``, each float as its round-trip ``repr``.

    Columns of an integer dtype are written as integers (a pack's support indices).

    Examples
    --------
    >>> import numpy as np
    >>> format_columns("x,r", [np.array([0.1, 2.0]), np.array([1.0, 0.5])])
    'x,r\\n0.1,1.0\\n2.0,0.5\\n'
    >>> format_columns("x,k", [np.array([0.5]), np.array([-1])])
    'x,k\\n0.5,-1\\n'
    """
    given = [np.asarray(c) for c in columns]
    if not given or given[0].size == 0:
        return f"{header}\n"
    if any(c.dtype.kind in "iu" for c in given):
        texts = [
            map(str, c.tolist()) if c.dtype.kind in "iu" else map(repr, c.astype(float).tolist())
            for c in given
        ]
        return f"{header}\n" + "\n".join(map(",".join, zip(*texts, strict=True))) + "\n"
    cols = [c.astype(np.float64, copy=False) for c in given]
    strings = iter(list(map(repr, np.column_stack(cols).ravel().tolist())))
    rows = zip(*([strings] * len(cols)), strict=True)
    return f"{header}\n" + "\n".join(map(",".join, rows)) + "\n"

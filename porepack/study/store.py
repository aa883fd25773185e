"""The results store of a sweep: one SQLite file, one committed row per finished scene.

Each scene's result is inserted and committed on its own as soon as it arrives, in a
write-ahead-log database, so a sweep killed at any moment leaves only whole rows and loses
no finished scene; rerunning the sweep computes only the scenes the store lacks. The store
records the sweep it belongs to and refuses results of another sweep.

Schema (version :data:`SCHEMA_VERSION`): the ``sweep`` table holds the configuration, the
porepack version, the stream version and sampler tag (`porepack.stream.stream_version`)
and the numpy, scipy and numba versions; every ``scenes`` row names its engine and its
domain (a JSON record with ``kind``: ``"strip"`` for disks, ``"box"`` for spheres, with
``width`` and ``boundary``), so another engine or domain needs no new column; a sweep of
spheres records ``dim: 3`` in its configuration. A scene whose pack has no bulk window (too
shallow) is a row of the ``scenes_without_window`` table instead, with the reason; read
back, it has porosity and window None and the reason in ``porosity_undefined``. A store
written with another stream version, or in the other dimension, is refused when a sweep
would resume it (its scenes came from other particles); stores without version columns
(schema 1) are stream version 0 and can still be read, to fit or plot their results.
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path
from types import TracebackType
from typing import Any

from porepack.domain import Domain
from porepack.errors import InputError
from porepack.io.record import library_versions, porepack_version
from porepack.io.tables import read_records, write_csv
from porepack.stream import describe_stream_version, stream_version
from porepack.study.sweep import Scene, SceneResult, SweepConfig

__all__ = [
    "CSV_COLUMNS",
    "SCHEMA_VERSION",
    "STORE_NAME",
    "SWEEP_ENGINE",
    "UNDEFINED_COLUMN",
    "ResultStore",
    "csv_columns",
    "read_results",
    "scene_domain",
]

#: File name of the store inside a sweep's output folder.
STORE_NAME = "results.sqlite"
#: Columns of ``results.csv``, one row a scene.
CSV_COLUMNS = (
    "mu", "sigma", "s", "repeat", "seed", "boundary", "width", "height", "law",
    "porosity", "window_y0", "window_y1", "disks", "seconds", "stop",
)  # fmt: skip

#: Version of the store's tables: 1 had no versions, engine or domain; 2 has them.
SCHEMA_VERSION = 2
#: The engine `porepack.study.sweep.run_scene` deposits with.
SWEEP_ENGINE = "native"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS sweep (
    id INTEGER PRIMARY KEY CHECK (id = 1),
    config TEXT NOT NULL,
    porepack_version TEXT NOT NULL,
    schema_version INTEGER NOT NULL,
    stream_version INTEGER NOT NULL,
    sampler TEXT NOT NULL,
    libraries TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS scenes (
    mu REAL NOT NULL, sigma REAL NOT NULL, repeat INTEGER NOT NULL, boundary TEXT NOT NULL,
    seed INTEGER NOT NULL, width REAL NOT NULL, height REAL NOT NULL, law TEXT NOT NULL,
    porosity REAL NOT NULL, window_y0 REAL NOT NULL, window_y1 REAL NOT NULL,
    disks INTEGER NOT NULL, seconds REAL NOT NULL, stop TEXT NOT NULL,
    engine TEXT NOT NULL, domain TEXT NOT NULL,
    PRIMARY KEY (mu, sigma, repeat, boundary)
);
CREATE TABLE IF NOT EXISTS scenes_without_window (
    mu REAL NOT NULL, sigma REAL NOT NULL, repeat INTEGER NOT NULL, boundary TEXT NOT NULL,
    seed INTEGER NOT NULL, width REAL NOT NULL, height REAL NOT NULL, law TEXT NOT NULL,
    reason TEXT NOT NULL, disks INTEGER NOT NULL, seconds REAL NOT NULL, stop TEXT NOT NULL,
    engine TEXT NOT NULL, domain TEXT NOT NULL,
    PRIMARY KEY (mu, sigma, repeat, boundary)
);
"""
#: Column of ``results.csv`` (after `csv_columns`) that holds why a scene's porosity is
#: undefined; written only when a scene has no bulk window.
UNDEFINED_COLUMN = "porosity_undefined"
_KEY = "mu, sigma, repeat, boundary"
_COMMON = "seed, width, height, law"


def scene_domain(scene: Scene) -> dict[str, Any]:
    """The domain record of a scene: ``{"kind": "strip", "width": ..., "boundary": ...}``
    for disks, ``{"kind": "box", ...}`` for spheres."""
    return scene.domain.to_dict()


#: Per dimension: the columns a sweep's ``results.csv`` adds to `CSV_COLUMNS` and the
#: grains it counts.
_EXTRA_COLUMNS: dict[int, tuple[str, ...]] = {2: (), 3: ("dim",)}
_KINDS = {2: "disks", 3: "spheres"}


def csv_columns(dim: int) -> tuple[str, ...]:
    """Columns of a sweep's ``results.csv``: `CSV_COLUMNS`, and ``dim`` for spheres (whose
    ``window_y0, window_y1`` are heights z and whose ``disks`` counts spheres)."""
    return (*CSV_COLUMNS, *_EXTRA_COLUMNS[dim])


def _canonical(config: SweepConfig) -> str:
    return json.dumps(config.to_dict(), sort_keys=True)


class ResultStore:
    """The SQLite results store of one sweep.

    Parameters
    ----------
    path : pathlib.Path
        The database file; created with its folder when missing.
    config : SweepConfig, optional
        The sweep the store belongs to. A new store records it; an existing store must
        have been written by the same sweep. None opens an existing store read-only in
        spirit (for fitting and plotting).
    """

    def __init__(self, path: Path, config: SweepConfig | None = None) -> None:
        self.path = Path(path)
        if config is None and not self.path.is_file():
            raise InputError(f"no results store at {self.path}; run 'porepack sweep' first")
        if config is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._db = sqlite3.connect(self.path, isolation_level=None, timeout=30.0)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA synchronous=NORMAL")
            self._db.executescript(_SCHEMA)
            columns = {c[1] for c in self._db.execute("PRAGMA table_info(sweep)")}
            versioned = "stream_version" in columns
            fields = "config, stream_version, sampler" if versioned else "config"
            row = self._db.execute(f"SELECT {fields} FROM sweep WHERE id = 1").fetchone()
        except sqlite3.DatabaseError as exc:
            raise InputError(f"{self.path} is not a porepack results store ({exc})") from None
        self.schema_version = SCHEMA_VERSION if versioned else 1
        if row is None:
            if config is None:
                raise InputError(f"{self.path} holds no sweep; run 'porepack sweep' first")
            current = stream_version()
            self._db.execute(
                "INSERT INTO sweep (id, config, porepack_version, schema_version, "
                "stream_version, sampler, libraries) VALUES (1, ?, ?, ?, ?, ?, ?)",
                (
                    _canonical(config), porepack_version(), SCHEMA_VERSION,
                    current["stream_version"], current["sampler"],
                    json.dumps(library_versions(), sort_keys=True),
                ),
            )  # fmt: skip
            self.config = config
            self.stream = current
        else:
            self.stream = (
                {"stream_version": int(row[1]), "sampler": str(row[2])} if versioned else {}
            )
            if config is not None and self.stream != stream_version():
                raise InputError(
                    f"the results store {self.path} holds packs of "
                    f"{describe_stream_version(self.stream)}, but this porepack draws "
                    f"{describe_stream_version(stream_version())}; a sweep cannot resume it, "
                    "choose a new --out folder"
                )
            stored = SweepConfig(**_config_kwargs(json.loads(row[0])))
            if config is not None:
                Domain.case(config.dim).require_dim(
                    stored.dim,
                    f"the results store {self.path} holds a sweep of {_KINDS[stored.dim]} "
                    f"(dim {stored.dim}), this one is of {_KINDS[config.dim]} (dim "
                    f"{config.dim}); a sweep cannot resume it, choose another --out",
                )
            if config is not None and _canonical(config) != row[0]:
                raise InputError(
                    f"the results store {self.path} was written by another sweep "
                    f"({_difference(stored, config)}); rerun with the same options to "
                    "resume it, or choose another --out"
                )
            self.config = stored

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def close(self) -> None:
        """Close the database."""
        self._db.close()

    def done(self) -> set[tuple[float, float, int, str]]:
        """Keys ``(mu, sigma, repeat, boundary)`` of the scenes already stored."""
        rows = self._db.execute(
            f"SELECT {_KEY} FROM scenes UNION ALL SELECT {_KEY} FROM scenes_without_window"
        )
        return {(float(m), float(s), int(k), str(b)) for m, s, k, b in rows}

    def missing(self) -> list[Scene]:
        """The sweep's scenes that the store lacks, in grid order."""
        done = self.done()
        return [scene for scene in self.config.scenes() if scene.key not in done]

    def add(self, result: SceneResult) -> None:
        """Insert one scene's result and commit it at once (a scene without a bulk window
        into ``scenes_without_window``)."""
        sc = result.scene
        if result.undefined is not None:
            self._db.execute(
                "INSERT INTO scenes_without_window VALUES "
                "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    sc.mu, sc.sigma, sc.repeat, sc.boundary, sc.seed, sc.width, sc.height,
                    sc.law, result.undefined, result.disks, result.seconds, result.stop,
                    SWEEP_ENGINE, json.dumps(scene_domain(sc), sort_keys=True),
                ),
            )  # fmt: skip
            return
        self._db.execute(
            "INSERT INTO scenes VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
            (
                sc.mu, sc.sigma, sc.repeat, sc.boundary, sc.seed, sc.width, sc.height,
                sc.law, result.porosity, result.y0, result.y1, result.disks, result.seconds,
                result.stop, SWEEP_ENGINE, json.dumps(scene_domain(sc), sort_keys=True),
            ),
        )  # fmt: skip

    def versions(self) -> dict[str, Any]:
        """The store's schema, stream version, sampler and library versions (``{}`` if old)."""
        out: dict[str, Any] = {"schema_version": self.schema_version, **self.stream}
        if self.schema_version >= 2:
            row = self._db.execute("SELECT libraries FROM sweep WHERE id = 1").fetchone()
            out["libraries"] = json.loads(row[0])
        return out

    def engines_and_domains(self) -> list[tuple[str, dict[str, Any]]]:
        """The distinct ``(engine, domain record)`` pairs of the stored scenes."""
        if self.schema_version < 2:
            return []
        rows = self._db.execute(
            "SELECT engine, domain FROM scenes UNION "
            "SELECT engine, domain FROM scenes_without_window ORDER BY 1, 2"
        )
        return [(str(e), json.loads(d)) for e, d in rows]

    def rows(self) -> list[dict[str, Any]]:
        """Every stored scene as a dict with the columns of `csv_columns`, in grid order; a
        scene without a bulk window has porosity and window None and the reason under
        `UNDEFINED_COLUMN`."""
        order = {scene.key: i for i, scene in enumerate(self.config.scenes())}
        cur = self._db.execute(
            f"SELECT {_KEY}, {_COMMON}, porosity, window_y0, window_y1, disks, seconds, stop, "
            f"NULL AS {UNDEFINED_COLUMN} FROM scenes UNION ALL "
            f"SELECT {_KEY}, {_COMMON}, NULL, NULL, NULL, disks, seconds, stop, reason "
            "FROM scenes_without_window"
        )
        names = [d[0] for d in cur.description]
        columns = csv_columns(self.config.dim)
        out = []
        for values in cur:
            row = dict(zip(names, values, strict=True))
            row["s"] = row["sigma"] / row["mu"]
            row["dim"] = self.config.dim
            record = {key: row[key] for key in columns}
            if row[UNDEFINED_COLUMN] is not None:
                record[UNDEFINED_COLUMN] = row[UNDEFINED_COLUMN]
            out.append(record)
        out.sort(key=lambda r: order.get((r["mu"], r["sigma"], r["repeat"], r["boundary"]), -1))
        return out

    def export_csv(self, path: Path) -> int:
        """Write ``results.csv`` (atomically) and return the number of rows; the column
        `UNDEFINED_COLUMN` is added when a scene has no bulk window."""
        rows = self.rows()
        columns = csv_columns(self.config.dim)
        if any(UNDEFINED_COLUMN in row for row in rows):
            columns = (*columns, UNDEFINED_COLUMN)
        return write_csv(path, rows, columns=columns)


def _config_kwargs(d: dict[str, Any]) -> dict[str, Any]:
    d = dict(d)
    d["combinations"] = tuple(tuple(c) for c in d["combinations"])
    d["boundaries"] = tuple(d["boundaries"])
    return d


def _difference(a: SweepConfig, b: SweepConfig) -> str:
    da, db = a.to_dict(), b.to_dict()
    for key in da:
        if da[key] != db.get(key):
            if key == "combinations":
                return (
                    f"its grid has {len(a.combinations)} combinations, this one "
                    f"{len(b.combinations)}"
                    if len(a.combinations) != len(b.combinations)
                    else "its grid has other combinations"
                )
            return f"{key} {da[key]!r} there, {db.get(key)!r} here"
    return "another configuration"


def read_results(path: Path) -> tuple[SweepConfig | None, list[dict[str, Any]]]:
    """Results of a sweep: from a folder's store, a store file, or a ``results.csv``.

    Returns the sweep configuration (None for a CSV) and the rows, numbers as floats and
    ints.
    """
    path = Path(path)
    if path.is_dir():
        if (path / STORE_NAME).is_file():
            path = path / STORE_NAME
        elif (path / "results.csv").is_file():
            path = path / "results.csv"
        else:
            raise InputError(
                f"{path} holds no sweep results ({STORE_NAME} or results.csv); run "
                "'porepack sweep --out' there first"
            )
    if not path.is_file():
        raise InputError(f"no such results file or folder: {path}")
    if path.suffix == ".csv":
        return None, _read_csv(path)
    with ResultStore(path) as store:
        return store.config, store.rows()


def _read_csv(path: Path) -> list[dict[str, Any]]:
    return read_records(
        path,
        what="results",
        required=("mu", "sigma", "porosity"),
        texts={"boundary", "law", "stop", UNDEFINED_COLUMN},
        ints={"repeat", "seed", "disks", "dim"},
        optional={"porosity", "window_y0", "window_y1"},
    )

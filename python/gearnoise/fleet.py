"""Fleet runs: one comparison per bag over a Dask cluster, results as a
Parquet dataset partitioned by rig and date (docs/fleet.md).

Layout of ``out``: ``rig=<RIG>/date=<YYYY-MM-DD>/<BAG>-<KEY>.parquet``, one
file per bag, the table of :func:`gearnoise.compare`. *rig* is the name of
the folder holding the bag (``fleet/rig-07/run-0042/`` → ``rig-07``);
*date* is the UTC date of the bag's first log time (its ``bag_start_time``).
*KEY* is the parameter set's ``params_hash`` and a hash of the comparison's
options: a re-run skips every bag whose file for the same key exists.
Read the dataset with ``pyarrow.dataset.dataset(out, partitioning="hive")``
or ``pandas.read_parquet(out)``.
"""

from __future__ import annotations

import glob
import hashlib
import json
import os
import time
import uuid
from typing import Any, Iterable, List, Optional, Union

import pyarrow as pa
import pyarrow.parquet as pq

from . import GearnoiseError, _gearnoise, _recorded, compare as _compare_one_bag

#: Columns of the summary table, one row per bag, in the order given.
SUMMARY_SCHEMA = pa.schema(
    [
        ("bag", pa.string()),
        ("rig", pa.string()),
        ("date", pa.string()),
        ("status", pa.string()),  # ok, skipped or error
        ("rows", pa.int64()),
        ("file", pa.string()),
        ("params_hash", pa.string()),
        ("error", pa.string()),
        pa.field("seconds", pa.float64(), metadata={"unit": "s"}),
    ]
)


def bags_of(paths_or_glob: Union[str, "os.PathLike[str]", Iterable[Any]]) -> List[str]:
    """The bags named: a path, a glob pattern, or an iterable of either
    (patterns expanded and sorted; duplicates removed, first kept)."""
    items = [paths_or_glob] if isinstance(paths_or_glob, (str, os.PathLike)) else list(paths_or_glob)
    out: List[str] = []
    for item in items:
        text = os.fspath(item)
        found = sorted(glob.glob(text)) if glob.has_magic(text) else [text]
        for f in found:
            if f not in out:
                out.append(f)
    return out


def rig_of(bag: str) -> str:
    """The rig of a bag: the name of the folder that holds it."""
    parent = os.path.basename(os.path.dirname(os.path.abspath(bag.rstrip("/"))))
    return _safe(parent or "unknown")


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def _options_hash(measured: str, options: dict) -> str:
    text = json.dumps({"measured": measured, **options}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:8]


def _row(bag, rig, status, *, date=None, rows=0, file=None, params_hash=None, error=None, seconds=0.0):
    return {
        "bag": bag,
        "rig": rig,
        "date": date,
        "status": status,
        "rows": rows,
        "file": file,
        "params_hash": params_hash,
        "error": error,
        "seconds": seconds,
    }


def _existing(out: str, rig: str, stem: str) -> Optional[str]:
    hits = sorted(glob.glob(os.path.join(glob.escape(out), f"rig={rig}", "date=*", glob.escape(stem) + ".parquet")))
    return hits[0] if hits else None


def compare_bag(bag: str, measured: str, options: dict, out: str) -> dict:
    """One bag of a fleet run (the Dask task): compares it, writes its file
    atomically (a retried task replaces it, never duplicates it) and returns
    its summary row. Never raises for a bad bag: the row holds the CLI's message."""
    start = time.perf_counter()
    rig = rig_of(bag)
    try:
        opts = dict(options)
        replay = bool(opts.pop("replay", None))
        _, params_hash = _gearnoise.compare_params(os.fspath(bag), replay, _recorded(opts))[0]
        stem = f"{_safe(os.path.basename(bag.rstrip('/')))}-{params_hash}-{_options_hash(measured, options)}"
        done = _existing(out, rig, stem)
        if done is not None:
            date = os.path.basename(os.path.dirname(done)).removeprefix("date=")
            rows = pq.read_metadata(done).num_rows
            return _row(bag, rig, "skipped", date=date, rows=rows, file=done, params_hash=params_hash,
                        seconds=time.perf_counter() - start)
        table = _compare_one_bag(bag, measured, **options)
        first = table.column("bag_start_time")[0].as_py()
        date = first.strftime("%Y-%m-%d") if first is not None else "unknown"
        folder = os.path.join(out, f"rig={rig}", f"date={date}")
        os.makedirs(folder, exist_ok=True)
        final = os.path.join(folder, stem + ".parquet")
        # A hidden temporary name (datasets skip names starting with "."), then an
        # atomic rename: a task killed mid-write leaves no half file in the dataset.
        tmp = os.path.join(folder, f".{stem}.{os.getpid()}.tmp")
        pq.write_table(table, tmp, compression="zstd")
        os.replace(tmp, final)
        return _row(bag, rig, "ok", date=date, rows=table.num_rows, file=final, params_hash=params_hash,
                    seconds=time.perf_counter() - start)
    except GearnoiseError as e:
        return _row(bag, rig, "error", error=str(e), seconds=time.perf_counter() - start)
    except Exception as e:  # a bug or an unreadable file: still a row, never a failed job
        return _row(bag, rig, "error", error=f"{type(e).__name__}: {e}", seconds=time.perf_counter() - start)


def compare(
    paths_or_glob: Union[str, "os.PathLike[str]", Iterable[Any]],
    measured: str,
    *,
    client: Any = None,
    out: Union[str, "os.PathLike[str]"] = "results/",
    progress: bool = True,
    **options: Any,
) -> pa.Table:
    """Compares every bag of a fleet: one task per bag on the Dask ``client``
    (``dask.distributed.Client``; None: in this process, one after another).

    ``measured`` and ``options`` are those of :func:`gearnoise.compare`.
    Writes the Parquet dataset under ``out`` (module docs: rig/date
    partitions, one file per bag and key) and returns the summary, one row
    per bag in the order given: ``bag``, ``rig``, ``date`` (UTC, of the bag
    start), ``status`` (``ok``, ``skipped``: results for the same key exist,
    ``error``: the CLI's message in ``error``), ``rows``, ``file``,
    ``params_hash``, ``seconds`` (s of the task). ``progress`` shows a bar
    (dask's ``progress``: text in a terminal, a widget in a notebook).
    """
    out = os.fspath(out)
    os.makedirs(out, exist_ok=True)
    bags = bags_of(paths_or_glob)
    if client is None:
        rows = []
        for i, bag in enumerate(bags):
            rows.append(compare_bag(bag, measured, options, out))
            if progress:
                print(f"\r[{i + 1}/{len(bags)}] bags", end="", flush=True)
        if progress and bags:
            print()
    else:
        key, run = _options_hash(measured, options), uuid.uuid4().hex[:8]
        futures = [
            client.submit(compare_bag, bag, measured, options, out, key=f"gearnoise-compare-{key}-{i}-{run}", pure=False)
            for i, bag in enumerate(bags)
        ]
        if progress:
            from distributed import progress as dask_progress

            dask_progress(futures)
        rows = client.gather(futures)
    return pa.Table.from_pylist(rows, schema=SUMMARY_SCHEMA)

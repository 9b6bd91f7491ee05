"""Reads gearnoise Parquet files with pyarrow and with DuckDB, independently of gearnoise.

Prints one JSON object keyed by file path: the columns (name, Arrow type, `unit` field
metadata), every row as pyarrow decodes it (timestamps as integer ns), what DuckDB's SQL
says of the same file (row count, mean of l_px_db, rows per point, scope or report), and the FNV-1a 64-bit
hash of each row's params_text computed here.
"""
import json
import sys

import duckdb
import pyarrow as pa
import pyarrow.parquet as pq


def fnv1a64(data: bytes) -> int:
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def main() -> None:
    out = {}
    con = duckdb.connect()
    for path in sys.argv[1:]:
        table = pq.read_table(path)
        columns = [
            [f.name, str(f.type), (f.metadata or {}).get(b"unit", b"").decode()]
            for f in table.schema
        ]
        # Timestamps as integer ns since the epoch (exact; datetime keeps only µs).
        for i, f in enumerate(table.schema):
            if pa.types.is_timestamp(f.type):
                table = table.set_column(i, f.name, table.column(i).cast(pa.int64()))
        rows = table.to_pylist()
        count = con.execute("SELECT count(*) FROM read_parquet(?)", [path]).fetchone()[0]
        mean_l_px = None
        if "l_px_db" in table.schema.names:
            mean_l_px = con.execute(
                "SELECT avg(l_px_db) FROM read_parquet(?)", [path]
            ).fetchone()[0]
        # Rows per grid point (analyze, sweep), scope (compare) or report (replay).
        key = next(k for k in ("point", "scope", "report") if k in table.schema.names)
        groups = con.execute(
            f"SELECT {key}, count(*) FROM read_parquet(?) GROUP BY {key} ORDER BY {key}", [path]
        ).fetchall()
        out[path] = {
            "columns": columns,
            "rows": rows,
            "duckdb": {"count": count, "mean_l_px_db": mean_l_px, "per_" + key: groups},
            "hashes": [format(fnv1a64(r["params_text"].encode()), "016x") for r in rows],
        }
    print(json.dumps(out))


main()

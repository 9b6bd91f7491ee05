"""Reads gearnoise Parquet files with pyarrow and with DuckDB, independently of gearnoise.

Prints one JSON object keyed by file path: the columns (name, Arrow type, `unit` field
metadata), every row as pyarrow decodes it (timestamps as ISO text), what DuckDB's SQL
says of the same file (row count, mean of l_px_db, rows per point), and the FNV-1a 64-bit
hash of each row's params_text computed here.
"""
import json
import sys

import duckdb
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
        rows = table.to_pylist()
        for r in rows:
            t = r.get("bag_start_time")
            r["bag_start_time"] = None if t is None else t.isoformat()
        count, mean_l_px = con.execute(
            "SELECT count(*), avg(l_px_db) FROM read_parquet(?)", [path]
        ).fetchone()
        per_point = con.execute(
            "SELECT point, count(*) FROM read_parquet(?) GROUP BY point ORDER BY point", [path]
        ).fetchall()
        out[path] = {
            "columns": columns,
            "rows": rows,
            "duckdb": {"count": count, "mean_l_px_db": mean_l_px, "per_point": per_point},
            "hashes": [format(fnv1a64(r["params_text"].encode()), "016x") for r in rows],
        }
    print(json.dumps(out))


main()

#!/usr/bin/env python3
"""Prints the per-iteration time ratio of two google-benchmark results (median aggregates)."""
import json
import sys


def median_ns(data, name):
    for b in data["benchmarks"]:
        if b.get("run_name", b["name"]) == name and b.get("aggregate_name") == "median":
            scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b["time_unit"]]
            return b["cpu_time"] * scale
    raise SystemExit(f"benchmark {name} not found")


def main(path, slow, fast):
    data = json.load(open(path))
    s, f = median_ns(data, slow), median_ns(data, fast)
    print(f"ratio {slow} / {fast} = {s:.1f} ns / {f:.1f} ns = {s / f:.1f}x")


if __name__ == "__main__":
    main(*sys.argv[1:4])

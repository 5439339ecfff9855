"""The Python package's costs: the overhead of spanrod.solve over the solve
itself, on the landing string and on a tiny scene, and the throughput of a
landing-string case table on one and on two dask worker processes.

    python benches/python/overhead.py [--repeat 200] [--cases 2000] [--chunk 50] [--json FILE]

Needs the package installed (`pip install ./python`) with pandas and
dask[distributed]. Every figure is a median over `--repeat` calls (the
overhead: in the least of three rounds), or the best of three runs of the
table; seconds (s) and ratios.
"""

import argparse
import json
import pathlib
import statistics
import time

import pandas as pd

import spanrod

ROOT = pathlib.Path(__file__).resolve().parents[2]


def overhead(scene, repeat):
    """Median wall time of spanrod.solve from Python, median of the solve's
    own `seconds` (in Rust; the model built before it), and the overhead: the median
    over calls of each call's wall time less its own solve's `seconds`. The
    difference of the two medians (`medians_difference_s`, beside it) mixes
    two calls' spreads: the solve's own varies from call to call by more
    than the overhead, which pairing each call with its solve removes."""
    spanrod.solve(scene)
    wall, inner = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        sol = spanrod.solve(scene)
        wall.append(time.perf_counter() - t0)
        inner.append(sol.seconds)
    w, s = statistics.median(wall), statistics.median(inner)
    o = statistics.median(a - b for a, b in zip(wall, inner))
    return {
        "call_s": w,
        "solve_s": s,
        "overhead_s": o,
        "overhead_fraction": o / s,
        "medians_difference_s": w - s,
    }


def rounds(scene, repeat, count=3):
    """`overhead` in `count` rounds: the round of least overhead (as timeit
    takes its best: what the machine's other work did not add), with every
    round's overhead beside it."""
    runs = [overhead(scene, repeat) for _ in range(count)]
    best = dict(min(runs, key=lambda r: r["overhead_s"]))
    best["rounds_overhead_s"] = [r["overhead_s"] for r in runs]
    return best


def cases(n):
    """`n` offsets of the landing string's top (m) on a 2-key grid, in snake
    order (20 per row)."""
    rows = []
    for k in range(n):
        j, i = divmod(k, 20)
        x = -19.0 + 2.0 * (i if j % 2 == 0 else 19 - i)
        rows.append({"ends.p0.position.0": x, "ends.p0.position.1": -20.0 + 0.1 * j})
    return pd.DataFrame(rows)


def throughput(scene, table, chunk, workers):
    import distributed

    import spanrod.dask

    with distributed.LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        spanrod.dask.run_cases(client, scene, table.iloc[: 2 * chunk], chunk=chunk)
        best = float("inf")
        for _ in range(3):
            t0 = time.perf_counter()
            out = spanrod.dask.run_cases(client, scene, table, chunk=chunk)
            best = min(best, time.perf_counter() - t0)
    assert out["converged"].all()
    return {"workers": workers, "seconds": best, "cases_per_s": len(table) / best}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=200)
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--chunk", type=int, default=spanrod.CHAIN)
    ap.add_argument("--json")
    a = ap.parse_args()
    landing = spanrod.Scene.from_toml(ROOT / "examples" / "landing_string.toml")
    tiny = spanrod.Scene.from_toml(ROOT / "examples" / "cantilever.toml").with_values({"rod.elements": 4})
    report = {
        "landing_string": rounds(landing, a.repeat),
        "tiny_cantilever_4_elements": rounds(tiny, a.repeat * 20),
    }
    table = cases(a.cases)
    t0 = time.perf_counter()
    spanrod.sweep(landing, table, chain=a.chunk, threads=1)
    report["sweep_one_thread"] = {"cases": a.cases, "seconds": time.perf_counter() - t0}
    one = throughput(landing, table, a.chunk, 1)
    two = throughput(landing, table, a.chunk, 2)
    report["dask"] = {"cases": a.cases, "chunk": a.chunk, "one": one, "two": two, "ratio": two["cases_per_s"] / one["cases_per_s"]}
    for k, v in report.items():
        print(k, json.dumps(v))
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(report, indent=2) + "\n")


if __name__ == "__main__":
    main()

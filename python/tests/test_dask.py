"""spanrod.dask.run_cases on a LocalCluster of two worker processes: a case
table of landing-string offsets gives exactly the numbers of the unsharded
`spanrod sweep --cases` run with the same chain length."""

import time

import pandas as pd
import pytest

import spanrod
import spanrod.dask
from conftest import ROOT
from test_spanrod import same_bits

distributed = pytest.importorskip("distributed")

LANDING = ROOT / "examples" / "landing_string.toml"
CASES = 200
CHUNK = 25


def table():
    """200 offsets of the landing string's top (m): a 20 x 10 grid, rows in
    snake order so that consecutive cases neighbour."""
    rows = []
    for j in range(10):
        xs = [-19.0 + 2.0 * i for i in range(20)]
        for x in xs if j % 2 == 0 else xs[::-1]:
            rows.append({"ends.p0.position.0": x, "ends.p0.position.1": -18.0 + 4.0 * j})
    return pd.DataFrame(rows)


def test_run_cases_on_two_workers_is_the_unsharded_cli(cli, tmp_path):
    cases = table()
    assert len(cases) == CASES
    csv = tmp_path / "cases.csv"
    cases.to_csv(csv, index=False, float_format="%.17g")
    out = tmp_path / "out.csv"
    t0 = time.perf_counter()
    cli("sweep", LANDING, "--cases", csv, "--chain", CHUNK, "--threads", 1, "--csv", out)
    cli_seconds = time.perf_counter() - t0
    expected = pd.read_csv(out)
    scene = spanrod.Scene.from_toml(LANDING)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            # Warm the workers (imports), then time the table.
            spanrod.dask.run_cases(client, scene, cases.iloc[:2], chunk=CHUNK)
            t0 = time.perf_counter()
            got = spanrod.dask.run_cases(client, scene, cases, chunk=CHUNK)
            dask_seconds = time.perf_counter() - t0
            workers = {w for w in client.run(lambda: 0)}
    assert len(workers) == 2
    assert len(got) == CASES and list(got.index) == list(range(CASES))
    assert got["converged"].all(), got[~got["converged"]]
    for column in expected.columns:
        if expected[column].dtype == float:
            assert same_bits(got[column], expected[column]), column
        else:
            assert list(got[column]) == list(expected[column]), column
    # The same table on one process, through spanrod.sweep.
    local = spanrod.sweep(scene, cases, chain=CHUNK, threads=1)
    for column in expected.columns:
        if expected[column].dtype == float:
            assert same_bits(local[column], got[column]), column
    print(
        f"\n{CASES} landing-string cases in chunks of {CHUNK}: CLI (1 thread) {cli_seconds:.3f} s, "
        f"dask on 2 worker processes {dask_seconds:.3f} s"
    )


def test_run_cases_takes_a_list_and_checks_the_chunk():
    scene = spanrod.Scene.from_toml(ROOT / "examples" / "cantilever.toml")
    cases = [{"ends.pl.z.force": -1.0 - 0.5 * i} for i in range(7)]
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as client:
        got = spanrod.dask.run_cases(client, scene, cases, chunk=3)
        with pytest.raises(ValueError):
            spanrod.dask.run_cases(client, scene, cases, chunk=0)
    want = spanrod.sweep(scene, cases, chain=3)
    assert same_bits(got["moment_p0"], want["moment_p0"])
    assert list(got["warm"]) == [False, True, True, False, True, True, False]

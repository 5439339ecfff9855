"""Case tables over a ``dask.distributed`` cluster.

:func:`run_cases` cuts a case table into chunks of consecutive cases, maps
them over a ``dask.distributed`` client (a ``LocalCluster``, a
``SLURMCluster`` of dask-jobqueue, a cloud cluster: any client) and returns
one table. Each chunk is one warm-start chain, solved by :func:`spanrod.sweep`
on its worker, so the results are those of ``spanrod.sweep(scene, cases,
chain=chunk)`` and of ``spanrod sweep --cases FILE --chain CHUNK``, whatever
the number of workers.
"""

from __future__ import annotations

from typing import Any

import spanrod

__all__ = ["run_cases"]


def _solve_chunk(scene: "spanrod.Scene", keys, rows, chain: int):
    # One chunk is one chain: the same chains as the unchunked table. Plain
    # lists in and out: they pickle faster than DataFrames.
    return spanrod._sweep_columns(scene, keys, rows, chain, 1)


def run_cases(client: Any, scene: "spanrod.Scene", cases: Any, chunk: int = spanrod.CHAIN):
    """Solves the case table ``cases`` on the workers of ``client``.

    Args:
        client: a ``dask.distributed.Client``.
        scene: the base :class:`spanrod.Scene` (sent to the workers once).
        cases: a pandas DataFrame (one column per dotted scene key) or a list
            of dicts with the same keys.
        chunk: cases per task; each task is one warm-start chain, so the
            results depend on ``chunk`` (as on ``spanrod.sweep``'s ``chain``)
            and not on the number of workers.

    Returns:
        the table :func:`spanrod.sweep` returns, rows in the order of ``cases``.

    Raises:
        spanrod.SceneError: a bad key or value (from the first chunk that has one).
        ValueError: ``chunk`` below 1.
    """
    import pandas as pd

    if int(chunk) < 1:
        raise ValueError(f"chunk = {chunk}: must be at least 1")
    chunk = int(chunk)
    keys, rows, index = spanrod._case_rows(cases)
    pieces = [rows[i : i + chunk] for i in range(0, len(rows), chunk)]
    # A key of its own (hash=False): two calls on the same scene must not
    # share, and release, one scattered copy.
    [remote_scene] = client.scatter([scene], broadcast=True, hash=False)
    n = len(pieces)
    futures = client.map(_solve_chunk, [remote_scene] * n, [keys] * n, pieces, [chunk] * n, pure=False)
    parts = client.gather(futures)
    if not parts:  # an empty table: its columns, from the scene alone
        parts = [spanrod._sweep_columns(scene, keys, rows, chunk, 1)]
    columns = {name: [v for part in parts for v in part[name]] for name in parts[0]}
    return pd.DataFrame(columns, index=index)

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


def _solve_chunk(scene: "spanrod.Scene", chunk: Any, chain: int):
    # One chunk is one chain: the same chains as the unchunked table.
    return spanrod.sweep(scene, chunk, chain=chain, threads=1)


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
    """
    import pandas as pd

    if int(chunk) < 1:
        raise ValueError(f"chunk = {chunk}: must be at least 1")
    chunk = int(chunk)
    if not isinstance(cases, pd.DataFrame):
        cases = pd.DataFrame(list(cases))
    pieces = [cases.iloc[i : i + chunk] for i in range(0, len(cases), chunk)]
    if not pieces:
        return spanrod.sweep(scene, cases, chain=chunk, threads=1)
    # A key of its own (hash=False): two calls on the same scene must not
    # share, and release, one scattered copy.
    [remote_scene] = client.scatter([scene], broadcast=True, hash=False)
    futures = client.map(_solve_chunk, [remote_scene] * len(pieces), pieces, [chunk] * len(pieces), pure=False)
    return pd.concat(client.gather(futures))

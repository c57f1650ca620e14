"""Whole datasets: every pair of a selection matched and scored, in this process or as
tasks of a Dask ``distributed`` cluster, with the maps, records and summary of ``bfm eval``.

>>> import bfm.batch
>>> ev = bfm.batch.evaluate("TOSCA_Isometric", pairs="every:29")        # doctest: +SKIP
>>> print(ev.summary)                                                  # doctest: +SKIP

Over a cluster (here two local worker processes; any ``dask.distributed.Client`` works,
e.g. one of dask-jobqueue's ``SLURMCluster``)::

    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        ev = bfm.batch.evaluate("TOSCA_Isometric", pairs="every:29", client=client)
    ev.mean("bfm"), ev.maps[("bfm", "cat0", "cat1")]

A dataset folder has the layout of ``bfm eval --dataset``: ``test_pairs.txt``,
``vtx_5k/NAME.off`` and the ground truth ``vtx_5k/corres/NAME.vts``.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _bfm

__all__ = ["METHODS", "Evaluation", "evaluate"]

#: The method names ``evaluate`` takes: ``bfm`` (the options given) and ``bfm-PRESET``.
METHODS: Tuple[str, ...] = tuple(_bfm.METHODS)

_Path = Union[str, "os.PathLike[str]"]
_Key = Tuple[str, str, str]


@dataclass(frozen=True)
class Evaluation:
    """The result of :func:`evaluate`.

    ``records``: one dict per (method, pair), as in ``bfm eval``'s ``pairs.json``
    (``method``, ``pair_a``, ``pair_b``, ``points``, ``direct`` and ``symmetric`` with
    ``mean``, ``mr``, ``curve``; ``seconds`` per stage), ordered by method, then pair.
    ``maps``: ``(method, a, b)`` → int64 array, the vertex of B for each vertex of A.
    ``summary``: the summary table ``bfm eval`` prints.
    """

    records: List[Dict[str, Any]]
    maps: Dict[_Key, np.ndarray]
    summary: str
    title: str
    _json: str

    def mean(self, method: str = "bfm") -> float:
        """The mean over pairs of the direct geodesic error of ``method``'s maps."""
        errors = [r["direct"]["mean"] for r in self.records if r["method"] == method]
        if not errors:
            raise ValueError(f"no records of method {method!r}")
        return float(np.mean([np.nan if e is None else e for e in errors]))

    def write(self, out: _Path) -> None:
        """Writes the files of ``bfm eval --out``: ``maps/METHOD/A_B.map``, ``pairs.csv``,
        ``pairs.json`` and ``mr.png``."""
        maps = [self.maps[_key(r)] for r in self.records]
        _bfm.report(self._json, maps, os.fspath(out), self.title)


def evaluate(
    dataset: _Path,
    pairs: Union[str, Sequence[Tuple[str, str]]] = "all",
    methods: Union[str, Sequence[str]] = "bfm",
    *,
    client: Any = None,
    cache: Optional[_Path] = None,
    out: Optional[_Path] = None,
    as_clouds: bool = False,
    preset: str = "default",
    **options: Any,
) -> Evaluation:
    """Matches and scores ``pairs`` of ``dataset`` with every method of ``methods``.

    ``pairs``: a selection as ``bfm eval --pairs`` takes it (``"all"``, ``"every:N"``,
    ``"first:N"``, ``"tuning:FILE"``, ``"validation:FILE"``, ``"A+B"``) or a list of
    ``(a, b)`` shape names. ``methods``: names of :data:`METHODS`, a list or
    comma-separated; they run on the options of ``preset`` and ``**options`` (those of
    :func:`bfm.match`). ``cache``: the geodesic cache folder (default: ``bfm eval``'s,
    ``~/.cache/bfm/geodesics/DATASET``); on a cluster, give a folder every worker shares.
    ``as_clouds``: match each shape as its shuffled vertex cloud (``bfm eval
    --as-clouds``). ``out``: also write the files of ``bfm eval --out`` there.

    Without ``client`` every pair runs in this process, as ``bfm eval`` runs them. With a
    Dask ``distributed`` client, each target shape's pairs are one task: its spectrum and
    geodesic rows are computed once, on the worker that runs the task. The maps and scores
    are those of ``bfm eval`` on the same pairs, whichever way they ran.
    """
    dataset = os.fspath(dataset)
    if isinstance(pairs, str):
        pairs = _bfm.dataset_pairs(dataset, pairs)
    else:
        pairs = [(str(a), str(b)) for a, b in pairs]
        if not pairs:
            raise ValueError("pairs: no pair given")
    if isinstance(methods, str):
        methods = [m.strip() for m in methods.split(",") if m.strip()]
    methods = list(methods)
    unknown = [m for m in methods if m not in METHODS]
    if unknown or not methods:
        raise ValueError(f"methods {unknown or methods!r}: expected some of {', '.join(METHODS)}")
    # Bad options fail here, before any task starts.
    _bfm.Matcher(preset, **options)
    settings = dict(
        cache=None if cache is None else os.fspath(cache),
        as_clouds=as_clouds,
        preset=preset,
        **options,
    )
    if client is None:
        parts = [_evaluate_group(dataset, pairs, methods, settings)]
    else:
        groups = _by_target(pairs)
        futures = client.map(
            _evaluate_group,
            [dataset] * len(groups),
            groups,
            [methods] * len(groups),
            [settings] * len(groups),
            pure=False,
        )
        parts = client.gather(futures)
    found: Dict[_Key, Tuple[Dict[str, Any], np.ndarray]] = {}
    for radii, records, maps in parts:
        for record, m in zip(records, maps):
            found[_key(record)] = (record, m)
    ordered = [found[(m, a, b)] for m in methods for a, b in pairs]
    records = [r for r, _ in ordered]
    text = json.dumps({"curve_radii": parts[0][0], "records": records})
    title = f"{os.path.basename(os.path.normpath(dataset))}: {len(pairs)} pairs"
    evaluation = Evaluation(
        records=records,
        maps={_key(r): m for r, m in ordered},
        summary=_bfm.report(text),
        title=title,
        _json=text,
    )
    if out is not None:
        evaluation.write(out)
    return evaluation


def _key(record: Dict[str, Any]) -> _Key:
    return (record["method"], record["pair_a"], record["pair_b"])


def _by_target(pairs: Sequence[Tuple[str, str]]) -> List[List[Tuple[str, str]]]:
    """The pairs grouped by target shape, groups in order of first appearance."""
    groups: Dict[str, List[Tuple[str, str]]] = {}
    for a, b in pairs:
        groups.setdefault(b, []).append((a, b))
    return list(groups.values())


def _evaluate_group(dataset, pairs, methods, settings):
    """One task: the matching-rate curve's radii, the records (dicts) and the maps of
    ``pairs``."""
    text, maps = _bfm.evaluate_pairs(dataset, pairs, methods, **settings)
    report = json.loads(text)
    return report["curve_radii"], report["records"], maps

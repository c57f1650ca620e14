"""Shared fixtures: small generated shapes (no data files)."""

import os
import pathlib

import numpy as np
import pytest

import bfm

REPO = pathlib.Path(__file__).resolve().parents[3]


def cli():
    """The bfm command-line tool (``$BFM_CLI``, else the test build's); skips without it."""
    path = pathlib.Path(os.environ.get("BFM_CLI") or REPO / "target" / "debug" / "bfm")
    if not path.exists():
        pytest.skip(f"the bfm command-line tool is not built ({path})")
    return path


@pytest.fixture(scope="session")
def pose_pair():
    """Two poses of the built-in figure, about 2000 vertices each, and the ground truth."""
    return bfm.pose_pair(vertices=2000, seed=1)


@pytest.fixture(scope="session")
def sphere():
    return bfm.icosphere(3)


def mean_geodesic_error(vb, fb, truth, found, samples=200):
    """Mean geodesic error / sqrt(area of B) over evenly spaced vertices of A."""
    rows = np.linspace(0, len(truth) - 1, samples).astype(np.int64)
    d = bfm.geodesic(vb, fb, sources=truth[rows])
    e = d[np.arange(len(rows)), found[rows]]
    tri = vb[fb]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1).sum()
    return float(e.mean() / np.sqrt(area))

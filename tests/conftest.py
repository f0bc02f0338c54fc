"""Shared fixtures: the baseline aircraft and its trims (computed once per session)."""
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
AIRCRAFT = ROOT / "config" / "aircraft" / "bo105.yaml"
KNOT = 0.514444


@pytest.fixture(scope="session")
def bo105():
    from rotorstudy.aircraft import load_aircraft

    return load_aircraft(AIRCRAFT)


@pytest.fixture(scope="session")
def trim_hover(bo105):
    from rotorstudy.trim import find_operating_point

    return find_operating_point(bo105, 0.0)


@pytest.fixture(scope="session")
def trim_v60(bo105):
    from rotorstudy.trim import find_operating_point

    return find_operating_point(bo105, 60 * KNOT)


def passage_times(ac, n):
    """n equally spaced times over one blade passage [s]."""
    tp = 2 * np.pi / (ac["n_blades"] * ac["Omega"])
    return tp * np.arange(n) / n

"""Shared fixtures of the Python test suite (run through CTest, which sets PYTHONPATH)."""
import os
import pathlib

import pytest

import mesotherm

SOURCE_DIR = pathlib.Path(os.environ.get("MESOTHERM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def cli():
    path = os.environ.get("MESOTHERM_CLI", "")
    if not path:
        pytest.fail("MESOTHERM_CLI is not set: run these tests through ctest")
    return path


def small_slab(cells=(4, 3), temperature=0.1):
    """A free-standing 2D hex crystal with a hot bottom row."""
    system = mesotherm.System.from_lattice("hex", cells=cells, boundary=("free", "free"), temperature=temperature)
    bottom = system.positions[:, 1].min()
    system.add_group("floor", hi=(float("inf"), bottom + 0.1))
    return system


def viscous_conducting_options():
    return mesotherm.ModelOptions(
        potential=mesotherm.Potential(mixing="linear", Tc=1.0),
        dissipation=mesotherm.Dissipation(eta=20.0, zeta=20.0),
        heat=mesotherm.Heat(conductivity=0.5),
        conditions=[mesotherm.GroupCondition("floor", velocity=(0.0, 0.0), temperature=0.6)],
    )


@pytest.fixture
def slab():
    return small_slab()


@pytest.fixture
def model_options():
    return viscous_conducting_options()

"""Case files from Python: load_case with overrides, the Case's live options, help texts."""
import pathlib
import re

import numpy as np
import pytest

import mesotherm


def test_load_case_with_overrides(source_dir):
    case = mesotherm.load_case(source_dir / "examples" / "melting-slab.toml",
                               {"run.t_end": 2.5, "heat.conductivity": 1.5, "system.cells": [4, 3],
                                "integrator.method": "cvode-bdf", "dissipation.enabled": False})
    assert case.run.t_end == 2.5
    assert case.model.heat.conductivity == 1.5
    assert not case.model.dissipation_enabled
    assert case.integrator.method == "cvode-bdf"
    assert case.model.potential.mixing == "first-order"
    assert len(case.overrides) == 5
    system = case.system()
    assert len(system) == 4 * 3 * 2 and system.dim == 2
    assert "floor" in system.groups
    assert [c.group for c in case.model.conditions] == ["floor"]
    assert case.model.conditions[0].temperature == 0.9


def test_case_options_are_live(source_dir):
    case = mesotherm.load_case(source_dir / "examples" / "viscous-squeeze.toml")
    case.run.t_end = 3.0
    case.model.heat.conductivity = 0.0
    assert case.run.t_end == 3.0 and case.model.heat.conductivity == 0.0
    sim = mesotherm.Simulation(case)
    assert sim.model.options.heat.conductivity == 0.0


def test_options_keywords_and_defaults_follow_the_case_file():
    integrator = mesotherm.IntegratorOptions()
    assert (integrator.method, integrator.linear_solver, integrator.rtol) == ("cvode-bdf", "auto", 1e-6)
    assert integrator.atol == {"position": 1e-8, "velocity": 1e-8, "temperature": 1e-8}
    integrator = mesotherm.IntegratorOptions(atol=1e-7, method="arkode-imex", rtol=1e-5)
    assert integrator.atol_velocity == 1e-7 and integrator.method == "arkode-imex"
    assert (integrator.verlet_scheme, integrator.verlet_lambda) == ("predictor-corrector", 0.5)
    integrator = mesotherm.IntegratorOptions(method="verlet", dt=0.01, verlet_scheme="groot-warren", verlet_lambda=1.0)
    assert (integrator.verlet_scheme, integrator.verlet_lambda) == ("groot-warren", 1.0)
    model = mesotherm.ModelOptions(dissipation=mesotherm.Dissipation(eta=3.0))
    assert model.dissipation_enabled and model.dissipation.eta == 3.0
    assert not mesotherm.ModelOptions().dissipation_enabled
    model.heat.conductivity = 2.0  # nested options are live
    assert model.heat.conductivity == 2.0
    assert "conductivity=2.0" in repr(model)
    with pytest.raises(AttributeError):
        model.conditions.append(mesotherm.GroupCondition("x"))  # a tuple: assign a list instead
    model.conditions = [mesotherm.GroupCondition("x", force=(0.0, -1.0))]
    assert model.conditions[0].force == (0.0, -1.0, 0.0)


def test_help_is_useful():
    for thing, words in ((mesotherm.Simulation, "advance_to"), (mesotherm.Model, "jacobian"),
                         (mesotherm.System, "view"), (mesotherm.run_case, "progress"),
                         (mesotherm.load_case, "overrides")):
        assert words in thing.__doc__ or any(words in (getattr(thing, a).__doc__ or "") for a in dir(thing))
    assert mesotherm.Simulation.__module__ == "mesotherm"
    assert "copy" in mesotherm.Simulation.temperatures.__doc__
    assert "view" in mesotherm.System.temperatures.__doc__


def test_lattice_systems():
    fcc = mesotherm.System.from_lattice("fcc", cells=(2, 2, 2), spacing=1.0)
    assert fcc.dim == 3 and len(fcc) == 32 and fcc.box.boundary == ("periodic",) * 3
    assert mesotherm.Box((0, 0, 0), (1, 2, 3)).boundary == ("free",) * 3
    assert mesotherm.Box((0, 0, 0), (1, 2, 3), ("periodic", "free", "periodic")).boundary == ("periodic", "free", "periodic")
    hexagonal = mesotherm.System.from_lattice("hex", cells=(3, 2), boundary="free", mass=2.0, temperature=0.3)
    assert len(hexagonal) == 12 and np.all(hexagonal.masses == 2.0) and np.all(hexagonal.temperatures == 0.3)
    d = np.linalg.norm(hexagonal.positions[:, None, :] - hexagonal.positions[None, :, :], axis=-1)
    assert np.min(d[d > 0]) == pytest.approx(1.0)


EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.toml")))
def test_every_example_case_loads_and_says_its_size(source_dir, name):
    """Each example is a valid case, and a size its header comment states ("N particles") is its own."""
    path = source_dir / "examples" / name
    case = mesotherm.load_case(path)
    system = case.system()
    text = path.read_text()
    stated = re.search(r"cells = \[[^\]]*\]\s*#\s*([\d,]+) particles", text)
    if stated:
        assert len(system) == int(stated.group(1).replace(",", "")), name
    assert case.run.output.startswith("results/"), f"{name} writes outside results/"


def test_materials_reach_the_model_from_python_and_from_a_case(source_dir):
    """A Material on a group changes that group's heat rates as the series rule says; the case's
    [[material]] arrives as ModelOptions.materials."""
    system = mesotherm.System.from_lattice("hex", cells=(4, 4), boundary="free", temperature=0.2)
    system.temperatures[:] = np.linspace(0.1, 0.5, len(system))
    right = [i for i in range(len(system)) if system.positions[i, 0] > 2.0]
    system.add_group("right", members=right)
    plain = mesotherm.ModelOptions(heat=mesotherm.Heat(conductivity=0.5))
    with_material = mesotherm.ModelOptions(heat=mesotherm.Heat(conductivity=0.5))
    with_material.materials = {"right": mesotherm.Material(name="tin", conductivity=0.5, capacity=4.0)}
    assert with_material.materials["right"].capacity == 4.0
    a = mesotherm.Model(system, plain)
    b = mesotherm.Model(system, with_material)
    y = a.initial_state()
    temperature = slice(2 * 2 * len(system), None)  # [x, v, T] in 2D
    rate_a, rate_b = a.rhs(0.0, y)[temperature], b.rhs(0.0, y)[temperature]
    # Same conductivity, capacity 4 instead of 1 on the right: the right's rates are a quarter.
    assert np.allclose(rate_b[right], rate_a[right] / 4.0, rtol=1e-12, atol=1e-15)
    left = [i for i in range(len(system)) if i not in right]
    assert np.allclose(rate_b[left], rate_a[left], rtol=1e-12, atol=1e-15)
    with pytest.raises(ValueError):
        mesotherm.Material(name="bad", capacity=-1.0)
    case = mesotherm.load_case(source_dir / "examples" / "composite-wall.toml")
    assert sorted(m.name for m in case.model.materials.values()) == ["a", "b"]

"""Every bad input gives mesotherm.Error (the library refused) or ValueError/TypeError (a bad
argument), with a message naming the cause; nothing crashes."""
import math

import numpy as np
import pytest

import mesotherm
from conftest import small_slab


def test_error_is_an_exception_subclass():
    assert issubclass(mesotherm.Error, Exception)
    assert not issubclass(mesotherm.Error, (ValueError, TypeError))


@pytest.mark.parametrize("make, error, words", [
    (lambda: mesotherm.Dissipation(eta=-1.0), ValueError, "eta"),
    (lambda: mesotherm.Dissipation(eta=math.nan), ValueError, "eta"),
    (lambda: mesotherm.Dissipation(etaa=1.0), TypeError, "etaa"),
    (lambda: mesotherm.Heat(conductivity=-0.5), ValueError, "conductivity"),
    (lambda: mesotherm.Heat(capacity="big"), TypeError, "capacity"),
    (lambda: mesotherm.Potential(mixing="sudden"), ValueError, "sudden"),
    (lambda: mesotherm.Potential(alpha=1.5), ValueError, "alpha"),
    (lambda: mesotherm.IntegratorOptions(method="rk45"), ValueError, "rk45"),
    (lambda: mesotherm.IntegratorOptions(rtol=0.0), ValueError, "rtol"),
    (lambda: mesotherm.IntegratorOptions(method="verlet"), ValueError, "dt"),
    (lambda: mesotherm.IntegratorOptions(verlet_scheme="gw"), ValueError, "gw"),
    (lambda: mesotherm.IntegratorOptions(verlet_lambda=2.0), ValueError, "verlet_lambda"),
    (lambda: mesotherm.IntegratorOptions(atol={"pos": 1e-8}), ValueError, "pos"),
    (lambda: mesotherm.ModelOptions(skin=math.inf), ValueError, "skin"),
    (lambda: mesotherm.ModelOptions(potential=3), TypeError, "potential"),
    (lambda: mesotherm.RunOptions(output_interval=0.0), ValueError, "output_interval"),
    (lambda: mesotherm.GroupCondition("floor", temperature=-1.0), ValueError, "temperature"),
    (lambda: mesotherm.GroupCondition("floor", velocity=(0.0, math.nan)), ValueError, "velocity"),
    (lambda: mesotherm.GroupCondition("floor", velocity=(1.0,)), ValueError, "velocity"),
    (lambda: mesotherm.Box((0, 0), (-1, 1)), ValueError, "box"),
    (lambda: mesotherm.Box((0, 0), (1, 1), boundary="sticky"), ValueError, "sticky"),
    (lambda: mesotherm.Box((0,), (1,)), ValueError, "2 or 3"),
    (lambda: mesotherm.System.from_lattice("hexagonal"), ValueError, "hexagonal"),
    (lambda: mesotherm.System.from_lattice("hex", cells=(3, 3, 3)), ValueError, "cells"),
    (lambda: mesotherm.System.from_lattice("hex", spacing=-1.0), ValueError, "spacing"),
    (lambda: mesotherm.System.from_lattice("hex", temperature=-0.1), ValueError, "temperature"),
    (lambda: mesotherm.System(np.zeros((3, 2))), TypeError, "box"),
    (lambda: mesotherm.System(np.zeros((3, 3)), box=mesotherm.Box((0, 0), (1, 1))), ValueError, "shape"),
    (lambda: mesotherm.System([[0, 0], [1, 0]], masses=[1.0, -1.0], box=mesotherm.Box((-1, -1), (2, 2))),
     ValueError, "mass"),
    (lambda: mesotherm.System([[0, 0], [1, math.nan]], box=mesotherm.Box((-1, -1), (2, 2))), ValueError, "finite"),
    (lambda: mesotherm.System("abc", box=mesotherm.Box((-1, -1), (2, 2))), TypeError, "string"),
    (lambda: mesotherm.System([[0, 0], [1, 0]], temperatures=[0.1], box=mesotherm.Box((-1, -1), (2, 2))),
     ValueError, "temperatures"),
])
def test_bad_options_and_systems(make, error, words):
    with pytest.raises(error, match=words):
        make()


def test_system_errors(slab):
    with pytest.raises(ValueError, match=r"shape \(24, 2\)"):
        slab.positions = np.zeros((23, 2))
    with pytest.raises(ValueError, match="finite"):
        slab.temperatures = np.full(24, np.inf)
    with pytest.raises(mesotherm.Error, match="nowhere"):
        slab.group("nowhere")
    with pytest.raises(ValueError, match="particle index"):
        slab.add_group("bad", members=[0, 99])
    with pytest.raises(ValueError, match="not both"):
        slab.add_group("bad", lo=(0, 0), members=[0])


def test_model_errors(slab):
    with pytest.raises(mesotherm.Error, match="missing"):
        mesotherm.Model(slab, mesotherm.ModelOptions(conditions=[mesotherm.GroupCondition("missing", temperature=1.0)]))
    options = mesotherm.ModelOptions()
    options.dissipation.eta = -1.0  # attributes check finiteness; the range is checked when building
    options.dissipation_enabled = True
    with pytest.raises(mesotherm.Error, match="eta"):
        mesotherm.Model(slab, options)
    model = mesotherm.Model(slab)
    y = model.initial_state()
    with pytest.raises(ValueError, match=r"expected shape \(120,\)"):
        model.rhs(0.0, y[:-1])
    with pytest.raises(ValueError, match=r"expected shape"):
        model.jacobian(0.0, y.reshape(-1, 5))
    bad = y.copy()
    bad[7] = np.nan
    with pytest.raises(ValueError, match="entry 7 is not finite"):
        model.rhs(0.0, bad)
    with pytest.raises(ValueError, match="t"):
        model.rhs(math.nan, y)
    with pytest.raises(ValueError, match="part"):
        model.rhs(0.0, y, part="stiff")
    with pytest.raises(TypeError):
        model.rhs(0.0, None)
    with pytest.raises(TypeError):
        model.rhs("zero", y)


def test_simulation_errors(slab):
    with pytest.raises(mesotherm.Error, match="dt"):
        options = mesotherm.IntegratorOptions()
        options.method = "verlet"
        mesotherm.Simulation(slab, integrator=options)
    sim = mesotherm.Simulation(slab)
    sim.advance_to(0.1)
    with pytest.raises(ValueError, match="before the current time"):
        sim.advance_to(0.05)
    with pytest.raises(ValueError, match="finite"):
        sim.advance_to(math.inf)
    with pytest.raises(ValueError, match=">= 0"):
        sim.temperatures = -np.ones(len(slab))
    with pytest.raises(ValueError, match="shape"):
        sim.velocities = np.zeros((len(slab), 3))
    with pytest.raises(TypeError):
        mesotherm.Simulation(slab, model="not options")


def test_solver_failure_is_a_mesotherm_error(slab, model_options):
    sim = mesotherm.Simulation(slab, model_options, mesotherm.IntegratorOptions(max_steps=3, max_step=0.01))
    with pytest.raises(mesotherm.Error, match="too much work"):
        sim.advance_to(100.0)
    assert 0.0 < sim.time < 100.0  # the last successful step
    assert np.all(np.isfinite(sim.state))


def test_case_errors(tmp_path, source_dir):
    with pytest.raises(mesotherm.Error, match="no-such-file"):
        mesotherm.load_case(tmp_path / "no-such-file.toml")
    case = source_dir / "examples" / "melting-slab.toml"
    with pytest.raises(mesotherm.Error, match="system.spacng"):
        mesotherm.load_case(case, {"system.spacng": 1.0})
    with pytest.raises(mesotherm.Error, match="system.mass"):
        mesotherm.load_case(case, {"system.mass": 0.0})
    with pytest.raises(TypeError, match="overrides"):
        mesotherm.load_case(case, "run.t_end=1")
    with pytest.raises(TypeError, match="path"):
        mesotherm.load_case(42)
    with pytest.raises(mesotherm.Error, match="unknown section"):
        mesotherm.parse_case("[solver]\nx = 1\n", "inline.toml")
    with pytest.raises(TypeError, match="progress"):
        mesotherm.run_case(case, {"run.t_end": 0.1}, output=tmp_path / "x.h5", progress=3)
    with pytest.raises(ValueError, match="load_case"):
        mesotherm.run_case(mesotherm.load_case(case), {"run.t_end": 0.1}, output=tmp_path / "y.h5")
    with pytest.raises(mesotherm.Error):
        mesotherm.H5mdReader(tmp_path / "missing.h5")
    not_h5 = tmp_path / "text.h5"
    not_h5.write_text("hello")
    with pytest.raises(mesotherm.Error):
        mesotherm.H5mdReader(not_h5)


def test_progress_callback_exception_stops_the_run(tmp_path, source_dir):
    def fail(progress):
        if progress.time > 0.2:
            raise RuntimeError("enough")

    output = tmp_path / "stopped.h5"
    with pytest.raises(RuntimeError, match="enough"):
        mesotherm.run_case(source_dir / "examples" / "melting-slab.toml",
                           {"run.t_end": 2.0, "run.output_interval": 0.5}, output=output, progress=fail)
    reader = mesotherm.H5mdReader(output)  # frames written so far are valid
    assert 1 <= len(reader) < 5
    assert (tmp_path / "stopped.checkpoint.h5").exists()

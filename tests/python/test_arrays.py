"""Array shapes, dtypes, views and copies, and what changing them does."""
import numpy as np
import pytest

import mesotherm
from conftest import small_slab


def test_system_arrays_are_writable_views(slab):
    n, d = len(slab), slab.dim
    assert (n, d) == (24, 2)
    for name, shape in (("positions", (n, d)), ("velocities", (n, d)), ("temperatures", (n,)), ("masses", (n,))):
        a = getattr(slab, name)
        assert a.shape == shape and a.dtype == np.float64, name
        assert a.flags.writeable and not a.flags.owndata, name
    slab.temperatures[:3] = 0.7
    assert np.all(slab.temperatures[:3] == 0.7)
    slab.velocities = np.ones((n, d))
    assert np.all(slab.velocities == 1.0)
    view = slab.masses
    view *= 2.0
    assert np.all(slab.masses == 2.0)


def test_system_from_arrays_copies_them():
    x = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.9]])
    box = mesotherm.Box((-2, -2), (3, 3))
    system = mesotherm.System(x, temperatures=[0.1, 0.2, 0.3], masses=[1, 2, 3], box=box)
    x[0, 0] = 99.0
    assert system.positions[0, 0] == 0.0
    assert list(system.masses) == [1, 2, 3]
    assert system.box.dim == 2 and system.box.boundary == ("free", "free")


def test_groups_by_region(slab):
    members = slab.group("floor")
    assert members.dtype.kind == "i"
    assert len(members) == 4  # one bottom-row particle per hex cell along x
    assert np.all(slab.positions[members, 1] < slab.positions[:, 1].min() + 0.1)
    top = slab.add_group("top", lo=(-np.inf, slab.positions[:, 1].max() - 0.1))
    assert set(slab.groups) == {"floor", "top"}
    assert len(top) == 4


def test_simulation_arrays_are_copies(slab, model_options):
    sim = mesotherm.Simulation(slab, model_options)
    n = len(slab)
    x, v, T, y = sim.positions, sim.velocities, sim.temperatures, sim.state
    assert x.shape == (n, 2) and v.shape == (n, 2) and T.shape == (n,) and y.shape == (5 * n,)
    assert all(a.dtype == np.float64 and a.flags.owndata for a in (x, v, T, y))
    T[:] = 5.0
    assert np.all(sim.temperatures < 1.0)
    layout = sim.layout
    np.testing.assert_array_equal(y[layout.temperatures], sim.temperatures)
    xs, vs, Ts = layout.split(y)
    np.testing.assert_array_equal(xs, x)
    Ts[0] = 42.0  # split gives views into y
    assert y[layout.temperatures][0] == 42.0


def test_the_simulation_copies_the_system(slab, model_options):
    sim = mesotherm.Simulation(slab, model_options)
    slab.temperatures[:] = 0.9
    assert np.all(sim.temperatures[sim.model.system.group("floor")] == 0.6)
    assert sim.temperatures.max() < 0.7


def test_assigned_temperatures_change_the_next_step(slab, model_options):
    sim = mesotherm.Simulation(slab, model_options)
    twin = mesotherm.Simulation(slab, model_options)
    sim.advance_to(0.5)
    twin.advance_to(0.5)
    np.testing.assert_array_equal(sim.state, twin.state)

    hot = sim.temperatures
    hot[-1] = 0.9                       # the top-right particle
    sim.temperatures = hot
    assert sim.time == 0.5
    assert sim.temperatures[-1] == 0.9
    assert sim.stats().steps == 0       # restarted there
    flows_before = sim.flows().reservoir_heat
    sim.advance_to(0.6)
    twin.advance_to(0.6)
    # The hot particle cools into its neighbours; the untouched twin does not see it.
    assert sim.temperatures[-1] < 0.9
    assert sim.temperatures[-1] > twin.temperatures[-1] + 0.1
    assert sim.flows().reservoir_heat != flows_before  # the accounting continued


def test_positions_and_velocities_assignment(slab, model_options):
    sim = mesotherm.Simulation(slab, model_options)
    v = sim.velocities
    v[:, 0] += 0.01
    sim.velocities = v
    free = np.setdiff1d(np.arange(len(slab)), slab.group("floor"))
    sim.advance_to(0.01)
    assert sim.velocities[free, 0].mean() > 0.005  # the free particles took the kick
    x = sim.positions
    sim.positions = x + np.array([0.5, 0.0])
    np.testing.assert_allclose(sim.positions, x + np.array([0.5, 0.0]))


def test_model_results_are_new_arrays(slab, model_options):
    model = mesotherm.Model(slab, model_options)
    y = model.initial_state()
    f = model.rhs(0.0, y)
    assert f.shape == y.shape and f.dtype == np.float64
    # x' = v: the position rates are the velocities
    np.testing.assert_array_equal(f[model.layout.positions], y[model.layout.velocities])
    assert model.total_forces(y).shape == (len(slab), 2)
    parts = model.energy_parts(y)
    assert model.energy(0.0, y) == pytest.approx(parts.total)
    assert model.rhs(0.0, list(y)).shape == y.shape  # any sequence of numbers is accepted


def test_energy_stats_flows(slab, model_options):
    sim = mesotherm.Simulation(slab, model_options)
    e0 = sim.energy()
    sim.advance_to(1.0)
    stats = sim.stats()
    assert stats.steps > 0 and stats.rhs_evaluations >= stats.steps
    assert stats.as_dict()["steps"] == stats.steps
    flows = sim.flows()
    e1 = sim.energy()
    assert flows.reservoir_heat > 0  # the hot floor heats the slab
    assert e1.total - e0.total == pytest.approx(flows.supplied + flows.closure_defect, rel=1e-2, abs=1e-6)
    assert "cvode-bdf" in sim.description


def test_write_h5md_snapshot(tmp_path, slab, model_options):
    sim = mesotherm.Simulation(slab, model_options)
    sim.advance_to(0.2)
    path = tmp_path / "snap.h5"
    sim.write_h5md(path)
    reader = mesotherm.H5mdReader(path)
    assert len(reader) == 1 and reader.dim == 2 and reader.particles == len(slab)
    frame = reader.frame(0)
    assert frame["time"] == 0.2
    np.testing.assert_array_equal(frame["positions"], sim.positions)
    np.testing.assert_array_equal(frame["temperatures"], sim.temperatures)
    np.testing.assert_array_equal(reader.masses, slab.masses)
    # restart a new simulation from the snapshot
    restarted = mesotherm.System(frame["positions"], frame["velocities"], frame["temperatures"], reader.masses,
                                 box=reader.box)
    assert len(restarted) == len(slab)


def test_h5md_writer_frames(tmp_path, slab, model_options):
    sim = mesotherm.Simulation(slab, model_options)
    path = tmp_path / "series.h5"
    with mesotherm.H5mdWriter(path, slab.box, slab.masses) as writer:
        for k, t in enumerate((0.0, 0.1, 0.2)):
            sim.advance_to(t)
            writer.append_frame(k, t, sim.positions, sim.velocities, sim.temperatures)
            writer.append_observables(k, t, {"total_energy": sim.energy().total})
    reader = mesotherm.H5mdReader(path)
    np.testing.assert_array_equal(reader.times, [0.0, 0.1, 0.2])
    steps, times, values = reader.observable("total_energy")
    assert list(steps) == [0, 1, 2] and len(values) == 3

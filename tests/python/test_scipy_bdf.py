"""An independent integrator on the same ODE: scipy's BDF with the model's exact Jacobian
agrees with mesotherm's cvode-bdf on a small viscous, conducting case."""
import numpy as np
import pytest
import scipy.sparse
from scipy.integrate import solve_ivp

import mesotherm
from conftest import small_slab, viscous_conducting_options

T_END = 2.0


def perturbed_system():
    system = small_slab(cells=(3, 2), temperature=0.1)
    rng = np.random.default_rng(7)
    system.velocities = 0.05 * rng.standard_normal(system.velocities.shape)
    system.temperatures = 0.1 + 0.2 * rng.random(len(system))
    return system


def test_jacobian_is_a_csr_matrix_matching_finite_differences(slab, model_options):
    model = mesotherm.Model(slab, model_options)
    y = model.initial_state()
    y[model.layout.velocities] += 0.01
    jac = model.jacobian(0.0, y)
    assert isinstance(jac, scipy.sparse.csr_matrix)
    assert jac.shape == (model.size, model.size)
    v = np.random.default_rng(1).standard_normal(model.size)
    h = 1e-6
    fd = (model.rhs(0.0, y + h * v) - model.rhs(0.0, y - h * v)) / (2 * h)
    scale = np.abs(fd).max()
    np.testing.assert_allclose(jac @ v, fd, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(model.jacobian_times_vector(0.0, y, v), jac @ v, rtol=1e-12, atol=1e-12 * scale)
    explicit = model.jacobian(0.0, y, part="explicit")
    implicit = model.jacobian(0.0, y, part="implicit")
    np.testing.assert_allclose((explicit + implicit) @ v, jac @ v, rtol=1e-12, atol=1e-12 * scale)


def test_scipy_bdf_agrees_with_cvode_bdf():
    system = perturbed_system()
    options = viscous_conducting_options()
    model = mesotherm.Model(system, options)
    y0 = model.initial_state()
    reference = solve_ivp(model.rhs, (0.0, T_END), y0, method="BDF", jac=model.jacobian,
                          rtol=1e-10, atol=1e-12)
    assert reference.success, reference.message
    assert reference.njev > 0

    sim = mesotherm.Simulation(system, options,
                               mesotherm.IntegratorOptions(method="cvode-bdf", rtol=1e-10, atol=1e-12))
    sim.advance_to(T_END)
    scipy_final = reference.y[:, -1]
    # Something happened: the state moved and heat flowed in from the floor.
    assert np.abs(scipy_final - y0).max() > 1e-2
    np.testing.assert_allclose(sim.state, scipy_final, rtol=0, atol=1e-9)  # measured: 2.4e-11
    # The two integrators are independent: cvode-bdf at a loose tolerance is further off.
    loose = mesotherm.Simulation(system, options, mesotherm.IntegratorOptions(rtol=1e-4, atol=1e-6))
    loose.advance_to(T_END)
    assert np.abs(loose.state - scipy_final).max() > np.abs(sim.state - scipy_final).max()

"""Energies, gradients and Hessians through the Python API against finite differences: the
potential V, Backward Euler's incremental potential and the static potential."""

import numpy as np
import pytest
import scipy.sparse

import sinew

from conftest import check_gradient, check_jacobian


@pytest.fixture
def deformed(beam_dict):
    """The small beam with a spring handle and a nodal force, a few steps into its swing."""
    sim = sinew.Simulation(beam_dict)
    sim.model.handles.attach(15, [0.35, 0.05, 0.1], 50.0)
    sim.model.nodal_forces.set_force(14, [0.0, 0.0, -0.3])
    for _ in range(3):
        sim.step()
    return sim


def test_potential_gradient_and_hessian(deformed):
    rng = np.random.default_rng(11)
    model = deformed.model
    free = model.free_dofs
    x0 = deformed.q.copy()

    def full(x_free):
        x = x0.copy().ravel()
        x[free] = x_free
        return x

    def V(x_free):
        return model.potential_energy(full(x_free))

    def dV(x_free):
        return model.potential_gradient(full(x_free)).ravel()[free]

    x = x0.ravel()[free]
    check_gradient(V, dV, x, rng, h=1e-7)
    check_jacobian(dV, lambda x_free: model.potential_hessian(full(x_free)), x, rng, h=1e-7)
    terms = model.term_values()
    assert sum(terms.values()) == pytest.approx(model.potential_energy())
    assert terms["springs"] > 0 and terms["nodal_forces"] != 0


def test_incremental_potential_derivatives(deformed):
    rng = np.random.default_rng(12)
    E = deformed.incremental_potential()
    v = E.initial_guess() + 0.01 * rng.standard_normal(E.num_variables)
    assert E.num_variables == deformed.model.num_free_dofs
    check_gradient(E.value, E.gradient, v, rng)
    check_jacobian(E.gradient, E.hessian, v, rng)
    H = E.hessian(v)
    assert isinstance(H, scipy.sparse.csc_matrix) and H.shape == (E.num_variables,) * 2
    assert abs(H - H.T).max() == 0
    upper = E.hessian(v, full=False)
    assert scipy.sparse.triu(upper).nnz == upper.nnz
    symmetric = upper + upper.T - scipy.sparse.diags(upper.diagonal())
    assert abs(symmetric - H).max() <= 1e-12 * abs(H).max()
    assert np.linalg.eigvalsh(E.hessian(v, projected=True).toarray()).min() > 0


def test_incremental_potential_is_what_a_step_minimizes(deformed):
    E = deformed.incremental_potential()
    report = deformed.step()
    v_star = deformed.model.restrict_to_free(deformed.v)
    g = E.gradient(v_star)
    assert E.stopping_measure(v_star, g) <= report["residual"] * (1 + 1e-6) + 1e-14
    assert E.stopping_measure(v_star) == E.stopping_measure(v_star, g)
    assert np.allclose(E.positions(v_star), deformed.q, rtol=0, atol=1e-12)
    assert E.value(v_star) == pytest.approx(report["objective"], rel=1e-12)
    # Its Hessian is M + h^2 hess V.
    h = deformed.dt
    M = deformed.model.mass_matrix()
    hess_V = deformed.model.potential_hessian(E.positions(v_star))
    assert abs(E.hessian(v_star) - (M + h * h * hess_V)).max() <= 1e-9 * abs(M).max()


def test_static_potential_derivatives(deformed):
    rng = np.random.default_rng(13)
    V = deformed.static_potential()
    x = V.initial_guess()
    check_gradient(V.value, V.gradient, x, rng, h=1e-7)
    check_jacobian(V.gradient, V.hessian, x, rng, h=1e-7)
    assert V.value(x) == pytest.approx(deformed.model.potential_energy())
    assert np.array_equal(V.positions(x), deformed.q)


def test_mass_matrix(beam):
    M = beam.model.mass_matrix()
    k = beam.model.num_free_dofs
    assert M.shape == (k, k)
    masses = np.repeat(beam.model.vertex_masses, 3)[beam.model.free_dofs]
    assert np.allclose(M.diagonal(), masses) and M.count_nonzero() == k  # lumped: diagonal


def test_objective_input_checks(beam):
    E = beam.incremental_potential()
    with pytest.raises(ValueError, match=r"x: expected a 1-D array of the 36 free DOFs"):
        E.value(np.zeros(35))
    with pytest.raises(ValueError, match="c must be positive"):
        beam.incremental_potential(c=0.0)

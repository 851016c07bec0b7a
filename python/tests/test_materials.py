"""Materials through the Python API: P and d2psi_dF2 against finite differences of psi and P
for every model, batched against single evaluations, projections, parameter conversions."""

import numpy as np
import pytest

import sinew

from conftest import relative_error

MODELS = sinew.available_materials()


def random_F(rng, n, near_inverted=False):
    """n deformation gradients around the identity; near_inverted ones have det F ~ 0.05."""
    F = np.eye(3) + 0.3 * rng.standard_normal((n, 3, 3))
    if near_inverted:
        U, _, Vt = np.linalg.svd(F)
        s = np.array([1.1, 0.9, 0.05])
        F = U @ (s[:, None] * Vt)
        F[np.linalg.det(F) < 0] *= -1
    return F


@pytest.mark.parametrize("name", MODELS)
@pytest.mark.parametrize("near_inverted", [False, True])
def test_P_and_hessian_match_finite_differences(name, near_inverted):
    rng = np.random.default_rng(7)
    material = sinew.Material(name)
    p = material.parameters_from_young_poisson(1e6, 0.3)
    h = 1e-6
    for F in random_F(rng, 4, near_inverted):
        P = material.P(F, p)
        H = material.d2psi_dF2(F, p)
        numeric_P = np.zeros((3, 3))
        numeric_H = np.zeros((9, 9))
        for i in range(3):
            for j in range(3):
                E = np.zeros((3, 3))
                E[i, j] = h
                numeric_P[i, j] = (material.psi(F + E, p) - material.psi(F - E, p)) / (2 * h)
                # Column i + 3j of H (vec(F) column-major) is d vec(P) / dF_ij.
                dP = (material.P(F + E, p) - material.P(F - E, p)) / (2 * h)
                numeric_H[:, i + 3 * j] = dP.T.ravel()
        scale_P = np.abs(P).max() + 1e-3 * p.max()
        scale_H = np.abs(H).max()
        assert np.abs(P - numeric_P).max() <= 1e-5 * scale_P, (name, F)
        assert np.abs(H - numeric_H).max() <= 1e-5 * scale_H, (name, F)
        assert np.allclose(H, H.T, rtol=0, atol=1e-9 * scale_H)


@pytest.mark.parametrize("name", MODELS)
def test_batched_equals_single_and_shapes(name):
    rng = np.random.default_rng(3)
    material = sinew.Material(name)
    p = material.parameters_from_lame(2e5, 1e6)
    F = random_F(rng, 6)
    psi, P, H = material.evaluate(F, p)
    assert psi.shape == (6,) and P.shape == (6, 3, 3) and H.shape == (6, 9, 9)
    for e in range(6):
        assert material.psi(F[e], p) == psi[e]
        assert np.array_equal(material.P(F[e], p), P[e])
        assert np.array_equal(material.d2psi_dF2(F[e], p), H[e])
    # One parameter row per F: a heterogeneous batch.
    rows = np.stack([material.parameters_from_lame(2e5 * (1 + e), 1e6) for e in range(6)])
    psi_rows = material.psi(F, rows)
    for e in range(6):
        assert psi_rows[e] == material.psi(F[e], rows[e])


@pytest.mark.parametrize("name", MODELS)
def test_rest_state_and_projection(name):
    material = sinew.Material(name)
    p = material.parameters_from_young_poisson(1e6, 0.45)
    if material.normalized_at_rest:
        assert abs(material.psi(np.eye(3), p)) < 1e-9
        assert np.abs(material.P(np.eye(3), p)).max() < 1e-6
    F = random_F(np.random.default_rng(5), 8, near_inverted=True)
    for how in ["clamp", sinew.PsdProjection.ABS]:
        H = material.d2psi_dF2(F, p, projection=how)
        smallest = np.linalg.eigvalsh(H).min(axis=1)
        assert (smallest >= -1e-8 * np.abs(H).max()).all(), (name, how)
    exact = material.d2psi_dF2(F, p)
    assert relative_error(sinew.project_psd(exact, "none"), exact) == 0
    clamped = sinew.project_psd(exact, "clamp")
    assert np.linalg.eigvalsh(clamped).min() >= -1e-8 * np.abs(exact).max()


def test_small_strain_moduli_and_lame_conversions():
    mu, lam = sinew.lame_from_young_poisson(1e6, 0.25)
    assert mu == pytest.approx(4e5) and lam == pytest.approx(4e5)
    E, nu = sinew.young_poisson_from_lame(mu, lam)
    assert E == pytest.approx(1e6) and nu == pytest.approx(0.25)
    material = sinew.Material("linear")
    moduli = material.small_strain_moduli(material.parameters_from_lame(mu, lam))
    assert moduli["shear"] == pytest.approx(mu)
    assert moduli["bulk"] == pytest.approx(lam + 2 * mu / 3)
    assert material.check_parameters(material.parameters_from_lame(mu, lam)) == ""
    assert "mu" in material.check_parameters([-1.0, 1.0])
    assert material.parameter_names == ["mu", "lambda"]
    assert set(MODELS) == {"linear", "corotated", "stvk", "neo_hookean", "neo_hookean_isochoric",
                           "stable_neo_hookean", "mooney_rivlin", "ogden", "fung",
                           "holzapfel_gasser_ogden", "captured"}


def test_inversion_and_eigensystem():
    F = np.diag([1.0, 1.0, -0.5])
    neo = sinew.Material("neo_hookean")
    assert not neo.tolerates_inversion and neo.psi(F, neo.parameters_from_lame(1, 1)) == np.inf
    snh = sinew.Material("stable_neo_hookean")
    p = snh.parameters_from_lame(1e5, 1e6)
    assert snh.tolerates_inversion and np.isfinite(snh.psi(F, p))
    system = snh.hessian_eigensystem(np.diag([1.1, 0.9, 1.0]), p)
    assert system is not None
    values, Q = system
    H = snh.d2psi_dF2(np.diag([1.1, 0.9, 1.0]), p)
    assert np.allclose(Q @ np.diag(values) @ Q.T, H, atol=1e-8 * np.abs(H).max())

"""Shared fixtures of the Python tests: small scenes, the repository root, the CLI, and the
finite-difference helper every derivative test uses.

The suite imports sinew from the build tree (ctest sets PYTHONPATH=<build>/python) and runs
with Debian's /usr/bin/python3, whose numpy, scipy and pytest come from apt.
"""

import copy
import os
import pathlib

import numpy as np
import pytest

import sinew

REPO = pathlib.Path(__file__).resolve().parents[2]

#: A small clamped beam under gravity: 3 x 1 x 1 cells, 16 vertices, 18 tets.
BEAM = {
    "name": "beam",
    "mesh": {"box": {"min": [0, 0, 0], "max": [0.3, 0.1, 0.1], "cells": [3, 1, 1]}},
    "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4,
                   "density": 1000}],
    "fixed": [{"select": {"side": "x_min"}}],
    "time": {"integrator": "backward_euler", "dt": 0.01, "duration": 0.1, "frame_dt": 0.02},
}


@pytest.fixture
def beam_dict():
    """A fresh copy of the small beam scene (edit it freely)."""
    return copy.deepcopy(BEAM)


@pytest.fixture
def beam(beam_dict):
    """A Simulation of the small beam scene."""
    return sinew.Simulation(beam_dict)


@pytest.fixture
def repo():
    """The repository root."""
    return REPO


@pytest.fixture
def cli():
    """Path of the sinew CLI (ctest passes it in SINEW_CLI); skips the test without it."""
    path = os.environ.get("SINEW_CLI", "")
    if not path or not os.path.exists(path):
        pytest.skip("the sinew CLI is not built (SINEW_CLI unset)")
    return path


def relative_error(a, b):
    """|a - b| / max(|a|, |b|, tiny), elementwise maximum."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    scale = np.maximum(np.maximum(np.abs(a), np.abs(b)), 1e-300)
    return float(np.max(np.abs(a - b) / scale)) if a.size else 0.0


def check_gradient(f, grad, x, rng, directions=3, h=1e-6, tolerance=1e-5):
    """Checks grad(x) against central differences of f along random unit directions.

    The directional derivative grad(x) . d is compared with (f(x + h d) - f(x - h d)) / 2h,
    relative to the gradient's norm (so cancellation in one direction cannot fail it).
    Prints the inputs when it fails.
    """
    g = np.asarray(grad(x), dtype=float)
    scale = max(np.linalg.norm(g), 1e-12)
    for _ in range(directions):
        d = rng.standard_normal(x.shape)
        d /= np.linalg.norm(d)
        numeric = (f(x + h * d) - f(x - h * d)) / (2 * h)
        analytic = float(np.sum(g * d))
        assert abs(numeric - analytic) <= tolerance * scale, (
            f"gradient check failed at x = {x!r}, d = {d!r}: "
            f"analytic {analytic}, numeric {numeric}")


def check_jacobian(grad, jac, x, rng, directions=3, h=1e-6, tolerance=1e-5):
    """Checks jac(x) (a matrix, dense or scipy.sparse) against central differences of grad."""
    J = jac(x)
    scale = max(float(abs(J).max()) if hasattr(J, "tocsc") else float(np.abs(J).max()), 1e-12)
    for _ in range(directions):
        d = rng.standard_normal(x.shape)
        d /= np.linalg.norm(d)
        numeric = (np.asarray(grad(x + h * d)) - np.asarray(grad(x - h * d))) / (2 * h)
        analytic = J @ d.ravel() if hasattr(J, "tocsc") else np.tensordot(J, d, axes=d.ndim)
        error = np.max(np.abs(np.ravel(numeric) - np.ravel(analytic)))
        assert error <= tolerance * scale, (
            f"Jacobian check failed at x = {x!r}, d = {d!r}: max error {error}, scale {scale}")

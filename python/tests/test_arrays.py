"""Arrays in and out: shapes, dtypes, views without copies, and exact round trips."""

import numpy as np
import pytest

import sinew


def test_positions_are_a_view_that_steps_update_in_place(beam):
    q = beam.q
    assert q.shape == (beam.model.num_vertices, 3)
    assert q.dtype == np.float64 and q.flags.c_contiguous and q.flags.writeable
    assert np.shares_memory(q, beam.q)  # the same memory on every access: no copy
    before = q.copy()
    beam.step()
    assert np.shares_memory(q, beam.q)
    assert not np.array_equal(q, before)  # the old reference sees the new state
    assert np.array_equal(q, beam.q)


def test_writes_through_the_view_reach_the_library(beam):
    free = ~beam.model.fixed_dofs
    beam.q[free] += 1e-3
    x = beam.q.copy()
    assert beam.model.potential_energy() == beam.model.potential_energy(x)
    assert beam.model.potential_energy() != beam.model.potential_energy(beam.model.rest_positions)
    beam.v[:, 1] = -0.5
    assert beam.energies()["kinetic"] == pytest.approx(0.5 * beam.model.total_mass * 0.25)


def test_setting_copies_with_shape_checks(beam):
    n = beam.model.num_vertices
    X = np.array(beam.model.rest_positions)
    target = X + 0.01
    beam.q = target
    assert np.array_equal(beam.q, target)
    beam.q = target.ravel() * 2  # (3n,) works too
    assert np.array_equal(beam.q, 2 * target)
    beam.v = np.zeros((n, 3), dtype=np.float32)  # converted
    assert beam.v.dtype == np.float64 and not beam.v.any()
    with pytest.raises(ValueError, match=r"q: expected shape \(16, 3\) or \(48,\), got \(15, 3\)"):
        beam.q = np.zeros((n - 1, 3))
    with pytest.raises(ValueError, match="expected an array of numbers"):
        beam.v = "fast"


def test_state_round_trips_exactly_through_a_step_boundary(beam):
    rng = np.random.default_rng(1)
    q = beam.model.rest_positions + 1e-3 * rng.standard_normal((beam.model.num_vertices, 3))
    beam.q = q
    beam.time = 0.25
    assert np.array_equal(beam.q, q) and beam.time == 0.25
    other = sinew.Simulation(beam.scene)
    other.q = beam.q
    other.v = beam.v
    other.time = beam.time
    a, b = beam.step(), other.step()
    assert np.array_equal(beam.q, other.q) and np.array_equal(beam.v, other.v)
    assert a["iterations"] == b["iterations"]


def test_rest_positions_are_read_only_and_outlive_the_simulation(beam_dict):
    sim = sinew.Simulation(beam_dict)
    X = sim.model.rest_positions
    assert not X.flags.writeable
    with pytest.raises(ValueError):
        X[0, 0] = 1.0
    del sim
    assert X.shape == (16, 3) and X[-1].tolist() == [0.3, 0.1, 0.1]


def test_box_mesh_layout_and_read_only_views():
    mesh = sinew.box_mesh([0, 0, 0], [1, 0.1, 0.1], [10, 1, 1])
    assert (mesh.num_vertices, mesh.num_tets) == (44, 60)
    assert mesh.X.shape == (44, 3) and mesh.T.shape == (60, 4) and mesh.T.dtype == np.int32
    assert mesh.X[1].tolist() == [0.1, 0.0, 0.0]  # vertex (i, j, k) = i + 11 (j + 2 k)
    assert mesh.X[11].tolist() == [0.0, 0.1, 0.0]
    assert not mesh.X.flags.writeable and not mesh.T.flags.writeable
    assert mesh.statistics()["total_volume"] == pytest.approx(0.01)
    assert mesh.boundary_faces().shape == (2 * (2 * 10 + 2 * 10 + 2), 3)


def test_mesh_from_arrays_and_medit_round_trip(tmp_path):
    mesh = sinew.box_mesh([0, 0, 0], [1, 2, 3], [2, 2, 1])
    copy = sinew.TetMesh(mesh.X, mesh.T, region=np.arange(mesh.num_tets) % 3)
    assert np.array_equal(copy.X, mesh.X) and np.array_equal(copy.T, mesh.T)
    sinew.write_medit(tmp_path / "box.mesh", copy)
    back = sinew.read_mesh(tmp_path / "box.mesh")
    assert np.array_equal(back.X, copy.X)
    assert np.array_equal(back.T, copy.T)
    assert np.array_equal(back.region, copy.region)


def test_negative_tets_are_reoriented_with_a_warning(caplog):
    X = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    with caplog.at_level("WARNING", logger="sinew"):
        mesh = sinew.TetMesh(X, [[0, 2, 1, 3]])
    assert mesh.T.tolist() == [[0, 2, 3, 1]]
    assert "reoriented 1 of 1 tets" in caplog.text


def test_real_mesh_files_read(repo):
    data = repo / "tests" / "data" / "mesh"
    for name in ["two_tets.mesh", "two_tets.node", "parametric_41.msh"]:
        mesh = sinew.read_mesh(data / name)
        assert mesh.num_tets >= 2 and mesh.X.shape[1] == 3
    extensions = [extension for extension, _ in sinew.supported_mesh_formats()]
    assert {".mesh", ".msh", ".node", ".ele"} <= set(extensions)


def test_model_arrays(beam):
    model = beam.model
    n, m = model.num_vertices, model.num_tets
    assert model.vertex_masses.shape == (n,)
    assert model.vertex_masses.sum() == pytest.approx(model.total_mass)
    assert model.total_mass == pytest.approx(1000 * 0.3 * 0.1 * 0.1)
    assert model.density.shape == (m,) and model.material_of_element.tolist() == [0] * m
    fixed = model.fixed_dofs
    assert fixed.shape == (n, 3) and fixed.dtype == np.bool_
    clamped = model.rest_positions[:, 0] == 0
    assert fixed[clamped].all() and not fixed[~clamped].any()
    free = model.free_dofs
    assert free.shape == (model.num_free_dofs,)
    assert np.array_equal(free, np.flatnonzero(~fixed.ravel()))
    values = np.arange(3 * n, dtype=float)
    assert np.array_equal(model.restrict_to_free(values), values[free])
    scattered = model.scatter_free(values[free], np.zeros((n, 3)))
    assert np.array_equal(scattered.ravel()[free], values[free])
    assert not scattered.ravel()[fixed.ravel()].any()
    assert model.deformation_gradients().shape == (m, 3, 3)
    assert np.allclose(model.deformation_gradients(), np.eye(3))
    assert model.stresses().shape == (m, 3, 3) and model.energy_densities().shape == (m,)
    assert model.boundary.shape[1] == 3
    assert model.potential_terms == ["elastic", "gravity", "nodal_forces", "springs"]


def test_output_writers(tmp_path, beam):
    model = beam.model
    sinew.write_vtu(tmp_path / "a.vtu", beam.q, model.mesh.T,
                    point_fields={"velocity": beam.v, "mass": model.vertex_masses},
                    cell_fields={"F": model.deformation_gradients()},
                    cell_int_fields={"material": model.material_of_element})
    sinew.write_pvd(tmp_path / "a.pvd", [(0.0, "a.vtu")])
    sinew.write_obj(tmp_path / "a.obj", beam.q, model.boundary)
    assert (tmp_path / "a.vtu").read_text().startswith("<?xml")
    assert "a.vtu" in (tmp_path / "a.pvd").read_text()
    obj = (tmp_path / "a.obj").read_text()
    assert obj.count("\nf ") + obj.startswith("f ") == model.boundary.shape[0]
    with pytest.raises(ValueError, match=r"point_fields\['bad'\]: expected an array with 16 rows"):
        sinew.write_vtu(tmp_path / "b.vtu", beam.q, model.mesh.T, point_fields={"bad": [1, 2]})

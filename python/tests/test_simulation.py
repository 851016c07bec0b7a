"""Scenes and simulations: the three ways to make a scene agree, a run equals the CLI's on the
same scene, per-step stats, and changing handles, loads and boundary conditions between steps."""

import csv
import json
import subprocess

import numpy as np
import pytest

import sinew


def test_scene_from_dict_json_and_file_agree(tmp_path, beam_dict):
    path = tmp_path / "beam.json"
    path.write_text(json.dumps(beam_dict))
    scenes = [sinew.scene_from_dict(beam_dict), sinew.scene_from_json(json.dumps(beam_dict)),
              sinew.load_scene(path)]
    assert [s.to_dict() for s in scenes[1:]] == [scenes[0].to_dict()] * 2
    assert scenes[2].source == str(path) and scenes[0].source == ""
    sims = [sinew.Simulation(s) for s in scenes]
    sims += [sinew.Simulation(path), sinew.Simulation(beam_dict)]
    for sim in sims:
        sim.step()
    for sim in sims[1:]:
        assert np.array_equal(sim.q, sims[0].q)
    scene = scenes[0]
    assert (scene.name, scene.integrator) == ("beam", "backward_euler")
    assert (scene.dt, scene.duration) == (0.01, 0.1)
    assert scene.gravity == (0.0, -9.81, 0.0) and scene.num_materials == 1
    complete = sinew.complete_scene(beam_dict)
    assert complete["solver"]["tolerance"] == 1e-8 and scene.to_dict(complete=False) == beam_dict
    assert "### `/mesh`" in sinew.scene_reference()


def test_numpy_values_in_scene_dicts(beam_dict):
    beam_dict["mesh"]["box"]["max"] = np.array([0.3, 0.1, 0.1])
    beam_dict["mesh"]["box"]["cells"] = [np.int64(3), 1, 1]
    beam_dict["materials"][0]["youngs_modulus"] = np.float64(1e5)
    sinew.Simulation(beam_dict).step()


def test_step_reports_every_stats_column(beam):
    report = beam.step()
    rows = beam.stats()
    assert len(rows) == 1 and set(rows[0]) <= set(report)  # a new stats column must reach step()
    for column, value in rows[0].items():
        if not column.endswith("_seconds"):
            assert value == report[column], column
    assert report["status"] == "ok" and report["converged"] and report["iterations"] >= 1
    assert report["residual"] <= 1e-8 and len(report["history"]) == report["iterations"]
    assert report["history"][0]["direction"] == "newton"
    assert isinstance(report["step"], int) and isinstance(report["residual"], float)


def test_run_equals_the_cli(tmp_path, beam_dict, cli):
    beam_dict["loads"] = {"springs": [{"select": {"indices": [15]}, "target": [0, 0.05, 0],
                                       "relative": True, "stiffness": 20.0}]}
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(beam_dict))
    subprocess.run([cli, "run", str(scene), "-o", str(tmp_path / "cli"), "--quiet"], check=True)
    sim = sinew.Simulation(scene)
    summary = sim.run(output_directory=tmp_path / "python")
    assert summary["steps"] == 10 and summary["frames"] == 6 and not summary["diverged"]

    def table(folder):
        with open(folder / "stats.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        return [{k: v for k, v in row.items() if not k.endswith("_seconds")} for row in rows]

    assert table(tmp_path / "python") == table(tmp_path / "cli")
    for name in ["frame_00005.vtu", "surface_00005.obj", "frames.pvd"]:
        ours = (tmp_path / "python" / name).read_bytes()
        assert ours == (tmp_path / "cli" / name).read_bytes(), name
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert cli_summary["steps"] == summary["steps"] and cli_summary["frames"] == summary["frames"]
    assert [row["step"] for row in sim.stats()] == list(range(1, 11))


def test_run_frames_and_callback(beam):
    seen = []

    def callback(progress):
        seen.append((progress["frame"], progress["step"], beam.q[15, 1]))

    summary = beam.run(frames=2, callback=callback)
    assert summary["steps"] == 4 and beam.steps_taken == 4
    assert [(f, s) for f, s, _ in seen] == [(0, 0), (1, 2), (2, 4)]
    assert seen[2][2] < seen[0][2]  # the tip sags
    assert beam.run()["steps"] == 6 and beam.steps_taken == 10
    assert beam.run()["steps"] == 0  # never past the duration


def test_callback_exceptions_stop_the_run(beam):
    def stop(progress):
        if progress["step"] >= 2:
            raise KeyboardInterrupt("enough")

    with pytest.raises(KeyboardInterrupt, match="enough"):
        beam.run(callback=stop)
    assert beam.steps_taken == 2 and np.isfinite(beam.q).all()


def test_drag_a_vertex_with_a_handle(beam_dict):
    beam_dict["loads"] = {"gravity": [0, 0, 0]}
    sim = sinew.Simulation(beam_dict)
    handles = sim.model.handles
    target = np.array([0.3, 0.1, 0.15])
    h = handles.attach(15, target, 200.0)
    assert handles.handles == {h: {"vertex": 15, "target": (0.3, 0.1, 0.15), "stiffness": 200.0}}
    for _ in range(10):
        sim.step()
    pulled = sim.q[15, 2]
    assert pulled > 0.1 + 0.01 and sim.energies()["springs"] > 0
    handles.move(h, [0.3, 0.1, 0.05])
    for _ in range(10):
        sim.step()
    assert sim.q[15, 2] < pulled
    handles.release(h)
    assert len(handles) == 0 and h not in handles and sim.energies()["springs"] == 0


def test_nodal_forces_and_load_scale(beam_dict):
    beam_dict["loads"] = {"gravity": [0, 0, 0],
                          "forces": [{"select": {"indices": [15]}, "force": [0, 0, 1.0]}]}
    sim = sinew.Simulation(beam_dict)
    forces = sim.model.nodal_forces
    assert forces.forces[15].tolist() == [0, 0, 1.0]
    forces.set_force(15, [0.1, 0.2, 0.3])
    assert forces.forces[15].tolist() == [0.1, 0.2, 0.3]
    forces.add_force(3, [0, 1, 0])
    assert forces.forces[3].tolist() == [0, 1, 0]
    sim.q[15] += [0.0, 0.0, 0.01]
    assert forces.energy() == pytest.approx(-(forces.forces * sim.q).sum())
    sim.set_load_scale(0.5)
    assert forces.energy() == pytest.approx(-0.5 * (forces.forces * sim.q).sum())
    forces.clear()
    assert not forces.forces.any()
    with pytest.raises(IndexError, match="vertex 16 is out of range"):
        forces.add_force(16, [0, 0, 1])


def test_set_boundary_conditions_between_steps(beam):
    h = beam.model.handles.attach(15, [0.3, 0.2, 0.1], 10.0)
    beam.model.nodal_forces.set_force(14, [0, 0, 0.5])
    beam.set_load_scale(0.5)
    q = beam.q
    for _ in range(2):
        beam.step()
    before = beam.q.copy()
    beam.set_boundary_conditions(fixed=[{"select": {"side": "x_max"}}])
    assert np.shares_memory(q, beam.q) and np.array_equal(beam.q, before)
    assert beam.time == pytest.approx(0.02)
    assert beam.model.fixed_dofs[beam.model.rest_positions[:, 0] == 0.3].all()
    assert not beam.model.fixed_dofs[beam.model.rest_positions[:, 0] == 0].any()
    assert beam.model.handles.handles[h]["vertex"] == 15
    assert beam.model.nodal_forces.forces[14].tolist() == [0, 0, 0.5]
    assert beam.scene.to_dict()["fixed"][0]["select"] == {"side": "x_max", "tolerance": 0.001}
    beam.step()
    held = beam.model.fixed_dofs[:, 0]
    assert np.allclose(beam.q[held], beam.model.rest_positions[held])
    assert [row["step"] for row in beam.stats()] == [1, 2, 3] and beam.steps_taken == 3
    assert beam.run()["steps"] == 7 and beam.steps_taken == 10
    with pytest.raises(sinew.SceneError, match=r"/fixed/0/select: .*selects no"):
        far = {"box": {"min": [5, 5, 5], "max": [6, 6, 6]}}
        beam.set_boundary_conditions(fixed=[{"select": far}])
    assert beam.model.fixed_dofs[beam.model.rest_positions[:, 0] == 0.3].all()  # unchanged


def test_prescribed_motion(beam_dict):
    sim = sinew.Simulation(beam_dict)
    keyframes = [{"time": 0.1, "translation": [0.1, 0, 0]}]
    sim.set_boundary_conditions(prescribed=[{"select": {"side": "x_max"}, "keyframes": keyframes}])
    sim.run()
    tip = sim.model.rest_positions[:, 0] == 0.3
    assert np.allclose(sim.q[tip, 0], 0.4)


def test_write_frame_and_stats(tmp_path, beam):
    beam.step()
    beam.write_frame(tmp_path, 3)
    beam.write_stats(tmp_path / "stats.csv")
    assert (tmp_path / "frame_00003.vtu").exists() and (tmp_path / "surface_00003.obj").exists()
    assert (tmp_path / "frames.pvd").exists()
    header = (tmp_path / "stats.csv").read_text().splitlines()[0].split(",")
    assert header == list(beam.stats()[0])


@pytest.mark.parametrize("integrator", sinew.available_integrators())
def test_every_integrator_steps(beam_dict, integrator):
    beam_dict["time"]["integrator"] = integrator
    if integrator in ("forward_euler", "symplectic_euler"):
        beam_dict["time"]["dt"] = 1e-5
        beam_dict["time"]["duration"] = 1e-4
        beam_dict["time"]["frame_dt"] = 0
    sim = sinew.Simulation(beam_dict)
    assert sim.integrator == integrator
    report = sim.step()
    assert report["status"] == "ok" and np.isfinite(sim.q).all()
    assert sim.is_implicit == (integrator not in ("forward_euler", "symplectic_euler"))

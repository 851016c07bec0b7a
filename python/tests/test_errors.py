"""Bad input raises Python exceptions carrying the library's messages, the same ones the CLI
prints."""

import json
import subprocess

import numpy as np
import pytest

import sinew


def test_exception_classes():
    assert issubclass(sinew.Error, RuntimeError)
    for cls in (sinew.InputError, sinew.SceneError):
        assert issubclass(cls, sinew.Error) and issubclass(cls, ValueError)
    assert sinew.Error.__module__ == "sinew" and sinew.InputError.__doc__


def test_missing_mesh_file():
    with pytest.raises(sinew.InputError) as info:
        sinew.read_mesh("no/such/mesh.msh")
    error = info.value
    assert str(error) == "no/such/mesh.msh: the file does not exist"
    assert (error.file, error.line) == ("no/such/mesh.msh", 0)
    assert error.problem == "the file does not exist"


def test_unsupported_mesh_format(tmp_path):
    path = tmp_path / "body.xyz"
    path.write_text("0 0 0")
    with pytest.raises(sinew.InputError, match=r"\.mesh"):
        sinew.read_mesh(path)


def test_bad_mesh_contents_name_the_line(repo):
    bad = sorted((repo / "tests" / "data" / "mesh" / "bad").glob("*.mesh"))
    assert bad, "tests/data/mesh/bad holds malformed meshes"
    for path in bad:
        with pytest.raises(sinew.InputError) as info:
            sinew.read_mesh(path)
        assert str(info.value).startswith(str(path) + ":"), str(info.value)


def test_json_syntax_error_names_the_line():
    with pytest.raises(sinew.InputError) as info:
        sinew.scene_from_json('{\n  "mesh": {\n  "box": 1,,\n}', source="broken.json")
    assert info.value.file == "broken.json" and info.value.line == 3
    assert str(info.value).startswith("broken.json:3:")


def test_duplicate_keys_are_errors():
    with pytest.raises(sinew.SceneError, match="duplicate key 'name'") as info:
        sinew.scene_from_json('{"name": "a", "name": "b"}')
    assert info.value.json_path == "/name"


def test_scene_errors_name_the_json_path(beam_dict):
    beam_dict["materials"][0]["poisson_ratio"] = 0.5
    with pytest.raises(sinew.SceneError) as info:
        sinew.scene_from_dict(beam_dict)
    assert info.value.json_path == "/materials/0/poisson_ratio"
    assert str(info.value).startswith("/materials/0/poisson_ratio: ")


def test_unknown_keys_get_a_hint(beam_dict):
    beam_dict["tme"] = beam_dict.pop("time")
    with pytest.raises(sinew.SceneError, match="did you mean 'time'"):
        sinew.scene_from_dict(beam_dict)


def test_values_json_cannot_hold(beam_dict):
    beam_dict["mesh"]["box"]["max"] = {1, 2, 3}
    with pytest.raises(sinew.SceneError, match=r"/mesh/box/max: a set cannot be written in JSON"):
        sinew.scene_from_dict(beam_dict)
    with pytest.raises(sinew.SceneError, match="keys must be strings"):
        sinew.scene_from_dict({1: "one"})


def test_model_errors_name_the_scene_file(tmp_path, beam_dict):
    beam_dict["fixed"] = [{"select": {"regions": ["clamp"]}}]
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(beam_dict))
    with pytest.raises(sinew.SceneError) as info:
        sinew.Simulation(path)
    assert str(info.value).startswith(f"{path}: /fixed/0/select")


def test_messages_equal_the_cli(tmp_path, beam_dict, cli):
    cases = {"syntax.json": '{"mesh": }',
             "range.json": json.dumps({**beam_dict, "time": {"dt": -1}}),
             "empty.json": json.dumps({**beam_dict, "fixed": [{"select": {"indices": [99]}}]})}
    for name, text in cases.items():
        path = tmp_path / name
        path.write_text(text)
        result = subprocess.run([cli, "validate", str(path)], capture_output=True, text=True)
        assert result.returncode == 1
        with pytest.raises(sinew.Error) as info:
            sinew.Simulation(sinew.load_scene(path))
        assert result.stderr.strip() == f"error: {info.value}", name


def test_library_errors():
    with pytest.raises(sinew.Error, match="unknown material 'rubber'; available materials: linear"):
        sinew.Material("rubber")
    with pytest.raises(sinew.Error, match="max must exceed min|max_corner"):
        sinew.box_mesh([0, 0, 0], [1, -1, 1], [1, 1, 1])
    with pytest.raises(sinew.Error, match="poisson_ratio"):
        sinew.lame_from_young_poisson(1e6, 0.5)
    X = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    with pytest.raises(sinew.InputError, match=r"tet 0 .*vertex 4|out of range|index"):
        sinew.TetMesh(X, [[0, 1, 2, 4]])


def test_handle_and_array_errors(beam):
    handles = beam.model.handles
    with pytest.raises(sinew.Error, match="stiffness must be a positive finite number, got -1"):
        handles.attach(0, [0, 0, 0], -1.0)
    with pytest.raises(sinew.Error, match="spring vertex 99 is out of range"):
        handles.attach(99, [0, 0, 0], 1.0)
    with pytest.raises(sinew.Error):
        handles.move(12345, [0, 0, 0])
    with pytest.raises(sinew.Error):
        handles.release(12345)
    with pytest.raises(ValueError, match="target: expected three numbers"):
        handles.attach(0, [0, 0], 1.0)
    material = sinew.Material("neo_hookean")
    with pytest.raises(ValueError, match=r"F: expected shape \(3, 3\) or \(n, 3, 3\), got \(2, 2"):
        material.psi(np.eye(2), [1, 1])
    with pytest.raises(ValueError, match=r"takes 2 parameters \(mu, lambda\)"):
        material.psi(np.eye(3), [1, 2, 3])
    with pytest.raises(ValueError, match="parameters: .*mu"):
        material.psi(np.eye(3), [-1, 1])
    with pytest.raises(ValueError, match="unknown PSD projection 'soft'"):
        material.d2psi_dF2(np.eye(3), [1, 1], projection="soft")
    with pytest.raises(TypeError, match="scene must be a sinew.Scene, a dict or the path"):
        sinew.Simulation(42)
    with pytest.raises(ValueError, match="frames must be >= 0"):
        beam.run(frames=-1)
    with pytest.raises(ValueError, match="unknown log level"):
        sinew.set_log_level("loud")

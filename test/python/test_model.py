"""ancfdae.Model: read, built from dicts, overridden by JSON path; bad input raises BadInput with
the message of the executable's error line."""
import json
import os
import pickle

import pytest

import ancfdae
from conftest import EXAMPLES, run_command

PENDULUM = os.path.join(EXAMPLES, "pendulum.json")


def test_from_json_and_from_dict_give_the_same_model():
    with open(PENDULUM) as f:
        data = json.load(f)
    assert ancfdae.Model.from_json(PENDULUM).to_dict() == data
    assert ancfdae.Model.from_dict(data) == ancfdae.Model.from_json(PENDULUM)
    # to_dict is a copy
    model = ancfdae.Model.from_dict(data)
    model.to_dict()["materials"][0]["E"] = 1.0
    assert model.to_dict() == data


def test_with_overrides_equals_editing_the_json():
    model = ancfdae.Model.from_json(PENDULUM)
    data = model.to_dict()
    data["materials"][0]["E"] = 2e8
    data["analysis"]["t_end"] = 1.0
    data["analysis"]["integrator"] = "hht"
    overridden = model.with_overrides({"materials[0].E": 2e8, "analysis.t_end": 1.0,
                                       "analysis.integrator": "hht"})
    assert overridden.to_dict() == data
    assert model.to_dict()["analysis"]["t_end"] == 2  # unchanged


def test_models_pickle():
    model = ancfdae.Model.from_json(PENDULUM).with_overrides({"analysis.t_end": 0.1})
    again = pickle.loads(pickle.dumps(model))
    assert again == model and again.source == PENDULUM


def bad_file(tmp_path, edit):
    data = ancfdae.Model.from_json(PENDULUM).to_dict()
    edit(data)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    return str(path)


@pytest.mark.parametrize("edit", [
    lambda d: d["bodies"][0]["section"].update(a1=-0.01),
    lambda d: d["materials"][0].update(E="stiff"),
    lambda d: d["analysis"].update(t_end=-1),
    lambda d: d["joints"][0].update(node="nowhere:start"),
    lambda d: d["analysis"].update(stray=1),
], ids=["section", "type", "range", "node", "unknown-key"])
def test_bad_models_raise_the_executables_message(tmp_path, edit):
    path = bad_file(tmp_path, edit)
    cli = run_command(["ancfdae", "run", path, "--out", str(tmp_path / "out")])
    assert cli.returncode == 2
    assert cli.stderr.startswith("ancfdae: error: ")
    with pytest.raises(ancfdae.BadInput) as e:
        ancfdae.run(ancfdae.Model.from_json(path))
    assert "ancfdae: error: " + str(e.value) + "\n" == cli.stderr


@pytest.mark.parametrize("path,value", [
    ("materials[3].E", 1.0), ("material[0].E", 1.0), ("analysis.t_end.x", 1.0), ("materials[0].E", "stiff"),
    ("materials[0].EE", 1.0), ("analysis..t_end", 1.0)])
def test_bad_overrides_raise_the_executables_message(tmp_path, path, value):
    setting = f"{path}={value}"
    cli = run_command(["ancfdae", "run", PENDULUM, "--set", setting, "--out", str(tmp_path)])
    assert cli.returncode == 2
    with pytest.raises(ancfdae.BadInput) as e:
        ancfdae.Model.from_json(PENDULUM).with_overrides({path: value})
    assert "ancfdae: error: " + str(e.value) + "\n" == cli.stderr


def test_a_missing_file_and_malformed_json_are_bad_input(tmp_path):
    with pytest.raises(ancfdae.BadInput, match="cannot open the file"):
        ancfdae.Model.from_json(tmp_path / "none.json")
    (tmp_path / "m.json").write_text('{"version": 2, "version": 2}')
    with pytest.raises(ancfdae.BadInput, match="duplicate key 'version'"):
        ancfdae.Model.from_json(tmp_path / "m.json")
    with pytest.raises(ancfdae.BadInput, match="bodies"):
        ancfdae.Model.from_dict({"materials": []})


def test_numpy_values_and_non_finite_numbers():
    import numpy as np
    model = ancfdae.Model.from_json(PENDULUM)
    assert model.with_overrides({"materials[0].E": np.float64(2e8), "analysis.t_end": np.array(1.0)}).to_dict()[
        "materials"][0]["E"] == 2e8
    with pytest.raises(ancfdae.BadInput, match="overrides: a value is not a finite number"):
        model.with_overrides({"analysis.t_end": float("nan")})
    with pytest.raises(ancfdae.BadInput, match="is not a JSON value"):
        model.with_overrides({"analysis.t_end": object()})

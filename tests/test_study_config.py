"""Study configs that extend another (peh_scene.study_config): keys replaced, ``set``
merged key by key, chains followed, and bad ``extends`` refused naming the key."""

import pytest
import yaml

from peh_scene.study_config import extend_config, load_study_config


def _write(path, data):
    path.write_text(yaml.safe_dump(data))
    return path


def test_keys_are_replaced_and_set_is_merged_through_a_chain(tmp_path):
    _write(tmp_path / "base.yaml", {"name": "base", "studies": ["tip", "length"],
                                    "set": {"a": 1, "b": 2}})  # fmt: skip
    _write(tmp_path / "mid.yaml", {"extends": "base.yaml", "set": {"b": 3}, "confirm": ["x"]})
    top = _write(tmp_path / "top.yaml", {"extends": "mid.yaml", "name": "top",
                                         "set": {"c": 4}, "studies": ["tip"]})  # fmt: skip
    got = load_study_config(top, tmp_path)
    assert got == {"name": "top", "studies": ["tip"], "confirm": ["x"],
                   "set": {"a": 1, "b": 3, "c": 4}}  # fmt: skip
    plain = {"name": "alone", "set": {"a": 1}}
    assert extend_config(plain, tmp_path) == plain


@pytest.mark.parametrize(
    "files, match",
    [
        ({"top.yaml": {"extends": "nowhere.yaml"}}, "extends: .*nowhere.yaml: no such file"),
        ({"top.yaml": {"extends": "list.yaml"}, "list.yaml": [1, 2]}, "extends: .*not a study"),
        ({"top.yaml": {"extends": "a.yaml"}, "a.yaml": {"extends": "top.yaml"}}, "extends itself"),
    ],
)
def test_a_bad_extends_is_refused_naming_it(files, match, tmp_path):
    for name, data in files.items():
        _write(tmp_path / name, data)
    with pytest.raises(ValueError, match=match):
        load_study_config(tmp_path / "top.yaml", tmp_path)


def test_a_level_is_measured_as_the_accuracy_study_level_of_its_mesh():
    """The accuracy study names its levels after their meshes: a level on fine's mesh
    (precise) has fine's errors and cost; a level without a mesh is its own name."""
    from peh_scene.study_config import record_level

    levels = {"coarse": {"fluid.mesh": "coarse"}, "precise": {"fluid.mesh": "fine"},
              "tiny": {}}  # fmt: skip
    assert record_level({"accuracy": "precise", "accuracy_levels": levels}) == "fine"
    assert record_level({"accuracy": "coarse", "accuracy_levels": levels}) == "coarse"
    assert record_level({"accuracy": "tiny", "accuracy_levels": levels}) == "tiny"

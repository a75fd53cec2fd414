import subprocess
import sys

import pytest
import yaml

from peh_scene import SceneError, load_scene, parse_scene


def test_defaults_are_the_papers_flag():
    sc = parse_scene({})
    assert sc.beam.length == 0.58
    assert sc.beam.clamp == (0.12, 0.3)
    assert sc.beam.layers.piezo.e31 == -12.54
    assert sc.analysis == "static"


@pytest.mark.parametrize(
    "data, field",
    [
        ({"beam": {"lenght": 0.5}}, "beam.lenght: unknown key (did you mean 'length'?)"),
        ({"beam": {"elements": "many"}}, "beam.elements"),
        (
            {"beam": {"layers": {"substrate": {"E": 1, "nu": 0.3, "rho": 1, "thickness": -1}}}},
            "beam.layers.substrate.thickness",
        ),
        ({"circuit": {"electrode": [0.5, 0.3]}}, "circuit.electrode: ends must satisfy x1 < x2"),
        # no length: C_p = c (x2 - x1) = 0 would leave the circuit without a capacitance
        ({"circuit": {"electrode": [0.4, 0.4]}}, "circuit.electrode: ends must satisfy x1 < x2"),
        ({"circuit": {"electrode": [0.1, 0.5]}}, "circuit.electrode: [0.1, 0.5] lies outside"),
        ({"time": {"dt": float("nan"), "end": 1.0}}, "time.dt: Input should be a finite number"),
        ({"loads": {"base_acceleration": {"amplitude": 1, "frequency": 2}}}, "time:"),
        (
            {"fluid": {}, "time": {"end": 1.0}, "initial": {"mode": 1, "tip_displacement": 0.01}},
            "initial: a coupled run starts from the undeformed fluid mesh",
        ),
        ({"fluid": {"max_courant": 0.0}, "time": {"end": 1.0}}, "fluid.max_courant"),
        ({"fluid": {"ddt": "CrankNicolson"}, "time": {"end": 1.0}}, "fluid.ddt"),
        ({"fluid": {"flag_thickness": -0.01}, "time": {"end": 1.0}}, "fluid.flag_thickness"),
        (
            {"fluid": {"geometry": "turek_hron", "flag_thickness": 0.01}, "time": {"end": 1.0}},
            "flag_thickness is only used with geometry 'channel'",
        ),
        (
            {
                "fluid": {"geometry": "turek_hron", "wall_grading": 4.0, "layer": {}},
                "time": {"end": 1.0},
            },
            "fluid: give one of layer and wall_grading with geometry 'turek_hron'",
        ),
        (
            {
                "fluid": {
                    "geometry": "existing",
                    "case": {"path": "own", "beam_patches": ["flap"]},
                    "layer": {},
                },
                "time": {"end": 1.0},
            },
            "fluid: layer is only used with geometries 'channel' and 'turek_hron'",
        ),
        (
            {
                "circuit": {
                    "electrode": [0.3, 0.5],
                    "segments": [{"electrode": [0.4, 0.6], "resistance": 100.0}],
                }
            },
            "circuit.segments.0.electrode: overlaps circuit.electrode",
        ),  # fmt: skip
        (
            {"circuit": {"segments": [{"electrode": [0.6, 0.8], "resistance": 100.0}]}},
            "circuit.segments.0.electrode: [0.6, 0.8] lies outside the beam",
        ),
        # a fixed step that does not divide the write interval: no restart point is written
        ({"fluid": {"dt": 7.0e-5}, "time": {"end": 1.0}}, "e.g. 6.99301e-05 s (n = 143)"),
    ],
)
def test_bad_scene_names_the_field(data, field):
    with pytest.raises(SceneError) as err:
        parse_scene(data)
    assert any(field in line for line in err.value.problems), err.value.problems


def test_every_problem_is_reported_once(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"beam": {"lenght": 1, "elements": -2, "width": 0}}))
    with pytest.raises(SceneError) as err:
        load_scene(path)
    assert len(err.value.problems) == 3


def test_cli_refuses_a_bad_scene_and_writes_nothing(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("beam: {elements: 0}\ncircuit: {electrode: [0.7, 0.12]}\n")
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "beam_solver", "run", str(path), "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 2
    assert any("beam.elements" in line for line in lines)
    assert any("circuit" in line and "x1 < x2" in line for line in lines)
    assert not out.exists()


@pytest.mark.parametrize(
    "path",
    sorted((__import__("pathlib").Path(__file__).parents[1] / "config/scenes").glob("*.yaml")),
)
def test_shipped_scenes_are_valid(path):
    load_scene(path)


def test_overrides_change_one_value_each_and_create_sections(tmp_path):
    path = tmp_path / "flag.yaml"
    path.write_text("beam: {elements: 40}\nfluid: {inlet_velocity: 15.0}\ntime: {end: 1.0}\n")
    scene = load_scene(
        path, ["fluid.inlet_velocity=10.3", "circuit.electrode=[0.4, 0.7]", "time.end=0.5"]
    )
    assert scene.fluid.inlet_velocity == 10.3
    assert tuple(scene.circuit.electrode) == (0.4, 0.7)
    assert scene.time.end == 0.5 and scene.beam.elements == 40
    assert load_scene(path).fluid.inlet_velocity == 15.0  # the file is left as it was


def test_the_turek_hron_layer_is_off_by_default_and_set_by_override():
    """The channel lays its layer by default; turek_hron only when asked, e.g. from the
    command line with a nested --set, at the documented 2 mm default first cell."""
    root = __import__("pathlib").Path(__file__).parents[1] / "config/scenes"
    assert parse_scene({"fluid": {}, "time": {"end": 1.0}}).fluid.layer is not None
    fsi2 = root / "turek_hron_fsi2.yaml"
    assert load_scene(fsi2).fluid.layer is None
    nu = 1e-3
    assert load_scene(fsi2, ["fluid.layer={}"]).fluid.layer.first_cell_height(nu) == 2e-3
    set_one = load_scene(fsi2, ["fluid.layer.first_cell=1.5e-3", "fluid.layer.growth=1.1"])
    assert set_one.fluid.layer.first_cell_height(nu) == 1.5e-3
    assert set_one.fluid.layer.growth == 1.1 and set_one.fluid.wall_grading == 1.0
    fsi3 = load_scene(
        root / "turek_hron_fsi3.yaml",
        ["fluid.layer.stokes_fraction=0.25", "fluid.layer.frequency=5.46"],
    )
    stokes = (2 * nu / (2 * 3.141592653589793 * 5.46)) ** 0.5  # 7.6 mm
    assert fsi3.fluid.layer.first_cell_height(nu) == pytest.approx(0.25 * stokes)


@pytest.mark.parametrize(
    "override, message",
    [
        (
            "fluid.inlet_velocty=10",
            "fluid.inlet_velocty: unknown key (did you mean 'inlet_velocity'?)",
        ),
        ("fluid.dt=-1", "fluid.dt: Input should be greater than 0"),
        (
            "beam.elements.n=3",
            "--set beam.elements.n: beam.elements is a value (40), not a section",
        ),
        ("fluid", "--set 'fluid': expected KEY.PATH=VALUE"),
        ("fluid.dt=[1", "--set fluid.dt: value '[1' is not valid YAML"),
    ],
)
def test_a_bad_override_names_itself(tmp_path, override, message):
    path = tmp_path / "flag.yaml"
    path.write_text("beam: {elements: 40}\n")
    with pytest.raises(SceneError) as err:
        load_scene(path, [override])
    assert len(err.value.problems) == 1
    assert err.value.problems[0].startswith(message), err.value.problems


def test_cli_takes_overrides(tmp_path):
    path = tmp_path / "flag.yaml"
    path.write_text("beam: {elements: 40}\n")
    proc = subprocess.run(
        [sys.executable, "-m", "peh_scene", "check", str(path), "--set", "beam.elements=12"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert yaml.safe_load(proc.stdout)["beam"]["elements"] == 12


def test_an_electrode_of_no_length_given_by_override_is_refused(tmp_path):
    path = tmp_path / "flag.yaml"
    path.write_text("beam: {elements: 40}\n")
    with pytest.raises(SceneError) as err:
        load_scene(path, ["circuit.electrode=[0.4, 0.4]"])
    assert err.value.problems == ["circuit.electrode: ends must satisfy x1 < x2 (got [0.4, 0.4])"]

"""Aircraft YAML validation: every non-physical or unknown entry stops with the key named."""
import copy

import numpy as np
import pytest
import yaml

from rotorstudy.aircraft import aircraft_from_dict, load_aircraft
from rotorstudy.errors import ConfigError
from rotorstudy.kernels import params as kp

from conftest import AIRCRAFT

BASE = yaml.safe_load(AIRCRAFT.read_text())


def mutate(path, value):
    data = copy.deepcopy(BASE)
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


# the "allowed" words are those of the common message form (rotorstudy.config.schema), the same
# as for the configuration: "a number > 0", "an integer >= 3 and <= 12", "one of: 'a', 'b'"
BAD = [
    (("airframe", "mass"), -2200.0, "airframe.mass", "> 0"),
    (("airframe", "mass"), 0.0, "airframe.mass", "> 0"),
    (("main_rotor", "omega"), 0.0, "main_rotor.omega", "> 0"),
    (("main_rotor", "radius"), "4.91 m", "main_rotor.radius", "a number > 0"),
    (("main_rotor", "n_blades"), 2, "main_rotor.n_blades", "an integer >= 3 and <= 12"),
    (("main_rotor", "n_blades"), 4.0, "main_rotor.n_blades", "integer"),
    (("main_rotor", "n_gauss"), 2, "main_rotor.n_gauss", "an integer >= 3 and <= 40"),
    (("main_rotor", "hinge"), "teetering", "main_rotor.hinge",
     "one of: 'centre_spring', 'offset_hinge'"),
    (("main_rotor", "hinge_offset_ratio"), 0.1, "main_rotor.hinge_offset_ratio", "centre_spring"),
    (("main_rotor", "K_beta"), -1.0, "main_rotor.K_beta", ">= 0"),
    (("main_rotor", "I_beta"), float("nan"), "main_rotor.I_beta", "finite"),
    (("main_rotor", "blade_mass"), 30.0, "main_rotor.blade_mass", "unknown key"),
    (("rotor",), {}, "rotor", "unknown key"),
    (("airframe", "Ixz"), 5000.0, "airframe.Ixz", "positive-definite"),
    (("fuselage", "X"), [1.0, 2.0], "fuselage.X", "a list of exactly 4 items"),
    (("atmosphere", "rho"), KeyError, "atmosphere.rho", "missing"),
    (("tail_rotor", "gear_ratio"), -5.25, "tail_rotor.gear_ratio", "> 0"),
]


@pytest.mark.parametrize("path, value, key, allowed", BAD, ids=[".".join(b[0]) + "=" + repr(b[1])
                                                               for b in BAD])
def test_bad_aircraft_rejected_with_key_and_allowed(path, value, key, allowed):
    with pytest.raises(ConfigError) as err:
        aircraft_from_dict(mutate(path, value))
    msg = str(err.value)
    assert key in msg
    assert allowed in msg


def test_missing_file_rejected(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_aircraft(tmp_path / "nope.yaml")


def test_invalid_yaml_rejected(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("airframe: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_aircraft(f)


def test_baseline_parameters(bo105):
    """The derived checks of reference/bo105.md."""
    assert bo105.lock_number == pytest.approx(5.07, abs=0.01)
    assert bo105.flap_frequency_ratio_sq == pytest.approx(1.248, abs=0.001)
    assert bo105.disc_area == pytest.approx(75.74, abs=0.01)
    assert bo105.tip_speed == pytest.approx(218.0, abs=0.1)
    w = bo105.params[kp.P_GAUSS + bo105.data["main_rotor"]["n_gauss"]:]
    assert np.sum(w) == pytest.approx(1.0)
    # hub above and behind the CG, tail rotor aft and up
    assert bo105["z_hub"] < 0 and bo105["x_hub"] < 0 and bo105["x_tr"] < 0 and bo105["z_tr"] < 0


def test_offset_hinge_alternative_gives_same_flap_frequency(bo105):
    """e/R = 0.142 without a spring gives lambda_beta^2 ~ 1.248 (reference bo105.md)."""
    data = mutate(("main_rotor", "hinge"), "offset_hinge")
    data["main_rotor"].update(hinge_offset_ratio=0.142, K_beta=0.0)
    ac = aircraft_from_dict(data)
    assert ac.flap_frequency_ratio_sq == pytest.approx(bo105.flap_frequency_ratio_sq, abs=0.005)


def test_every_problem_reported_at_once_with_the_file(tmp_path):
    text = AIRCRAFT.read_text().replace("mass: 2200.0", "mass: -1.0", 1).replace(
        "n_blades: 4 ", "n_blades: 1 ", 1)
    f = tmp_path / "two.yaml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=r"invalid aircraft data \(2 problems\)") as err:
        load_aircraft(f)
    assert f"aircraft[{f}].airframe.mass: got -1.0" in str(err.value)
    assert f"aircraft[{f}].main_rotor.n_blades: got 1" in str(err.value)


def test_duplicate_key_rejected(tmp_path):
    """The aircraft file is read like the configuration: a second equal key is an error, not
    silently the value used."""
    f = tmp_path / "dup.yaml"
    f.write_text(AIRCRAFT.read_text().replace("  g: 9.81", "  g: 9.81\n  mass: 2100.0", 1))
    with pytest.raises(ConfigError, match=r"duplicate key 'mass'"):
        load_aircraft(f)


def test_cleaned_data_are_floats_in_schema_order():
    data = mutate(("airframe", "mass"), 2200)               # an integer where a number is due
    ac = aircraft_from_dict(data)
    assert isinstance(ac.data["airframe"]["mass"], float)
    assert isinstance(ac.data["main_rotor"]["n_blades"], int)
    assert all(isinstance(c, float) for c in ac.data["fuselage"]["N"])
    assert list(ac.data) == ["name", "airframe", "atmosphere", "main_rotor", "tail_rotor",
                             "fuselage", "tailplane", "fin", "modelling"]

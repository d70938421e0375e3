"""RobotParams validation: exact one-line errors naming the field."""

import pytest

from wholebody.exceptions import ParameterError
from wholebody.params import RobotParams, load_robot_params


def test_paper_table_one():
    p = load_robot_params("paper")
    assert (p.mass_kg, p.com_height_m, p.sigma_x_m, p.sigma_y_m, p.dt_s, p.gravity_mps2) == (
        50.0, 0.697, 0.11, 0.06, 0.001, 9.81)
    assert (p.height_m, p.foot_length_m, p.foot_width_m) == (1.35, 0.23, 0.14)
    assert p.sigma("x") == 0.11 and p.sigma("y") == 0.06
    assert p.omega0 == pytest.approx((9.81 / 0.697) ** 0.5, rel=1e-15)


@pytest.mark.parametrize("field,value,message", [
    ("mass_kg", 0.0, "mass_kg: must be a finite positive number, got 0.0"),
    ("mass_kg", -50.0, "mass_kg: must be a finite positive number, got -50.0"),
    ("com_height_m", float("inf"), "com_height_m: must be a finite positive number, got inf"),
    ("sigma_x_m", 0.0, "sigma_x_m: must be a finite positive number, got 0.0"),
    ("sigma_y_m", -0.06, "sigma_y_m: must be a finite positive number, got -0.06"),
    ("dt_s", 0.0, "dt_s: must be a finite positive number, got 0.0"),
    ("mass_kg", "50", "mass_kg: must be a number, got '50'"),
    ("dt_s", 1e-7, "dt_s: sampling period 1e-07 s is below 1e-6 s"),
    ("dt_s", 0.5, "dt_s: sampling period 0.5 s is pathological for this LIPM: omega0*T = 1.88 > 1 "
                  "(need T <= 0.267 s)"),
    ("com_height_m", 2.0, "com_height_m: must be below the robot height height_m=1.35, got 2.0"),
    ("sigma_x_m", 0.12, "sigma_x_m: must not exceed half the foot length (foot_length_m/2 = 0.115), got 0.12"),
    ("sigma_y_m", 0.08, "sigma_y_m: must not exceed half the foot width (foot_width_m/2 = 0.07), got 0.08"),
])
def test_bad_values_exact_message(field, value, message):
    kwargs = dict(name="paper", mass_kg=50.0, com_height_m=0.697, sigma_x_m=0.11, sigma_y_m=0.06,
                  dt_s=0.001, height_m=1.35, foot_length_m=0.23, foot_width_m=0.14)
    kwargs[field] = value
    with pytest.raises(ParameterError) as info:
        RobotParams(**kwargs)
    assert str(info.value) == message
    assert info.value.field == field


def test_unknown_robot_and_axis():
    with pytest.raises(ParameterError) as info:
        load_robot_params("nosuchrobot")
    assert str(info.value).startswith("robot: unknown robot 'nosuchrobot' (available: ")
    with pytest.raises(ParameterError, match=r"^axis: must be 'x' or 'y', got 'z'$"):
        load_robot_params("paper").sigma("z")


def test_unknown_key_rejected():
    with pytest.raises(ParameterError, match=r"^massa_kg: unknown robot parameter"):
        RobotParams.from_mapping({"massa_kg": 1.0}, "r")
    with pytest.raises(ParameterError, match=r"^mass_kg: is required$"):
        RobotParams.from_mapping({"com_height_m": 0.7, "sigma_x_m": 0.1, "sigma_y_m": 0.1}, "r")

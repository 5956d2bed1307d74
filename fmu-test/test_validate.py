"""Every packed FMU passes fmpy's validation (schema, variable names, structure)."""
import pytest
from fmpy.validation import validate_fmu

from loop_helpers import fmu_path


@pytest.mark.parametrize("name", ["tsmcspo.fmu", "hydraulic_servo.fmu", "valve_amplifier.fmu"])
def test_fmu_validates(name):
    problems = validate_fmu(fmu_path(name))
    assert problems == [], problems

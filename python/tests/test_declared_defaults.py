"""Python keywords take their defaults from the C++ declarations (nothing restated)."""
import inspect

import idcal


def _defaults(function):
    return {name: p.default for name, p in inspect.signature(function).parameters.items()
            if p.default is not inspect.Parameter.empty}


def test_diffusion_keywords_are_the_declared_diffusion_keys():
    declared = idcal.declared_defaults(idcal.describe_diffusion())
    for function in (idcal.diffuse, idcal.IDDERegressor.__init__):
        defaults = _defaults(function)
        for key, value in declared.items():
            assert key in defaults, (function.__name__, key)
            expected = tuple(value) if isinstance(value, list) else value
            assert defaults[key] == expected, (function.__name__, key, defaults[key], value)


def test_calibrate_model_and_robot_are_the_declared_pipeline_defaults():
    declared = idcal.declared_defaults(idcal.describe_pipeline())
    defaults = _defaults(idcal.calibrate)
    assert defaults["model"] == declared["calibration.model"] == "mcpc"
    assert defaults["robot"] == declared["calibration.robot"]

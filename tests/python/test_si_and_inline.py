"""Issue 20 in Python: a study dict may hold a model dict, and `set=` takes the SI keys the
results return (a relief optimise() gives in metres goes back as it is).

Run by scripts/test.sh:  PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python
"""
import pathlib

import pytest

import gearopt

ROOT = pathlib.Path(__file__).resolve().parents[2]
GEARS = ROOT / "configs" / "gears"
STUDIES = ROOT / "configs" / "studies"

STUDY = {"name": "TEST-1-static", "objective": "ste-ptp", "torque": 700,
         "design": {"variables": "both", "shapes": "linear"},
         "search": {"algorithm": "crs2-lm+bobyqa", "max_evaluations": 60, "seed": 1}}


def test_a_study_dict_may_hold_a_model_dict():
    from_file = gearopt.optimise({**STUDY, "model": str(GEARS / "TEST-1.yaml")})
    model = gearopt.load(GEARS / "TEST-1.yaml")
    # The model's keys as a dict: the YAML model TEST-1.yaml read back (convert's document).
    inline = gearopt.optimise({**STUDY, "model": model_dict()})
    assert inline["best"]["value"] == from_file["best"]["value"]
    assert inline["best"]["pinion"] == from_file["best"]["pinion"]
    assert model.units == "english"
    # A bad key of the inline model is named as the study's model's.
    with pytest.raises(gearopt.InputError, match=r"model: pinion\.teeth"):
        gearopt.optimise({**STUDY, "model": {**model_dict(), "pinion": {**model_dict()["pinion"], "teeth": 2}}})


def model_dict():
    import yaml  # noqa: PLC0415 - PyYAML is Debian's python3-yaml, a test dependency of the module's docs
    return yaml.safe_load((GEARS / "TEST-1.yaml").read_text())


def test_set_takes_the_si_keys_optimise_returns():
    best = gearopt.optimise({**STUDY, "model": str(GEARS / "TEST-1-metric.yaml"), "torque": 79.0893803193317})["best"]
    assert best["pinion"]["amount_m"] > 0
    overrides = {}
    for gear in ("pinion", "gear"):
        overrides[f"modification.{gear}.type"] = best[gear]["shape"]
        overrides[f"modification.{gear}.start_roll_deg"] = best[gear]["start_roll_deg"]
        overrides[f"modification.{gear}.amount_m"] = best[gear]["amount_m"]
    model = gearopt.load(GEARS / "TEST-1-metric.yaml", set=overrides)
    assert model.units == "metric"
    ptp = model.static()["ste_ptp_m"]
    # The relief the search found, fed back in metres into a µm model: the same PTP STE (the
    # conversion's 15 significant digits move it by far less than 1e-9).
    assert ptp == pytest.approx(best["value"], rel=1e-9)
    with pytest.raises(gearopt.InputError, match=r"amount_Pa = 1: unknown key"):
        gearopt.load(GEARS / "TEST-1-metric.yaml", set={"modification.pinion.amount_Pa": 1})

"""The scenario's JSON Schema: the presets validate against it, and mistakes a schema can see
are caught by it as by the crate."""

import copy

import pytest

import windborne_debris as w

jsonschema = pytest.importorskip("jsonschema")


def test_every_preset_validates_against_the_schema():
    schema = w.scenario_schema()
    assert schema["$schema"].endswith("2020-12/schema") and schema["title"] == "Scenario"
    for sc in [
        w.kordi_scenario_deg(30.0),
        w.kordi_scenario_deg(45.0, setup="mean-wind-cfd"),
        w.kordi_scenario_deg(0.0, paper=True),
        w.kordi_scenario_deg(15.0, field="prime-wake"),
        w.with_gust(w.kordi_scenario_deg(60.0), w.OrnsteinUhlenbeckGust([0.1, 0.1, 0.1], [1, 1, 1])),
    ]:
        jsonschema.validate(sc, schema)


def test_mistakes_the_schema_sees_are_refused_by_it_and_by_the_crate():
    schema = w.scenario_schema()
    good = w.kordi_scenario_deg(30.0)
    typo = dict(good, time_stpe=0.01)
    wrong_type = copy.deepcopy(good)
    wrong_type["initial_state"]["position"] = [0.6, 7.56]  # two coordinates
    text = copy.deepcopy(good)
    text["integration"]["time_step"] = "0.05"
    for bad in (typo, wrong_type, text):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(bad, schema)
        with pytest.raises(w.WindborneError):
            w.check_scenario(bad)

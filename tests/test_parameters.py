import pytest

from saltation import parameters
from saltation.parameters import ConfigError


def test_every_parameter_has_unit_doc_and_source():
    for p in parameters.PARAMETERS:
        assert p.unit and p.doc and p.source, p.name
        assert p.convert(p.default) == p.default, p.name  # defaults pass their own checks


def test_resolve_converts_strings_and_keeps_defaults():
    p = parameters.resolve({"restitution": "0.5", "stop_when_settled": "off",
                            "callback_interval": "5"})
    assert p["restitution"] == 0.5 and p["stop_when_settled"] is False
    assert p["callback_interval"] == 5 and p["diameter"] == 2.0e-4


@pytest.mark.parametrize("overrides, words", [
    ({"restitutoin": "0.3"}, "unknown parameter 'restitutoin'"),
    ({"restitution": "abc"}, "not a valid float"),
    ({"restitution": "1.5"}, "must be <= 0.99"),
    ({"dt_fraction": "2.5"}, "time step over the shortest contact duration"),
    ({"contact_model": "sticky"}, "not one of normal, letter, viscous, friction"),
        ({"contact_model": "letter", "pair_backend": "granular"}, "exists only in the plugin"),
        ({"dt_fraction": 0.5}, "too long a step for the restitution correction"),
    ({"callback_interval": "2.5"}, "not a valid int"),
    ({"release_height_min": "30"}, "release_height_max must be >= release_height_min"),
])
def test_bad_values_give_one_clear_error(overrides, words):
    with pytest.raises(ConfigError, match=words.replace("(", r"\(")):
        parameters.resolve(overrides)


def test_schema_properties_cover_every_parameter():
    props = parameters.json_schema_properties()
    assert set(props) == set(parameters.BY_NAME)
    assert props["contact_model"]["enum"] == ["normal", "letter", "viscous", "friction"]
    assert props["dt_fraction"]["maximum"] == 2.0


def test_readme_parameter_table_is_the_generated_one():
    from pathlib import Path

    readme = (Path(__file__).parents[1] / "README.md").read_text()
    assert parameters.markdown_table() in readme, "run `saltation params --readme README.md`"

"""Invalid cases raise CaseError (a ValueError) naming each field, its value
and the rule, with the command line's message; nothing panics."""

import pytest

import crash_revisited as cr
from conftest import EXAMPLES

GOOD = (EXAMPLES / "intersection.toml").read_text()


def bad_case(tmp_path, old, new):
    text = GOOD.replace(old, new, 1)
    assert text != GOOD
    p = tmp_path / "bad.toml"
    p.write_text(text)
    return p, text


def test_a_broken_rule_names_the_field(tmp_path, crash):
    p, text = bad_case(tmp_path, "weight = 3000", "weight = -3000")
    with pytest.raises(cr.CaseError) as info:
        cr.run(p)
    e = info.value
    assert isinstance(e, ValueError)
    assert {"path": "vehicle[1].weight", "value": "-3000", "rule": e.errors[0]["rule"]} in e.errors
    assert e.errors[0]["rule"].startswith("must be")
    # The command line's message, word for word (it prints "error: " first, exit 2).
    code, _, err = crash("run", p, "--json")
    assert code == 2
    assert err == f"error: {e}\n"
    # The same case as text: the same errors, no path in front.
    with pytest.raises(cr.CaseError) as info2:
        cr.run(text)
    assert info2.value.errors == e.errors
    assert str(e) == f"{p}: {info2.value}"


def test_every_broken_rule_is_listed(tmp_path):
    text = GOOD.replace("weight = 3000", "weight = -3000", 1).replace("friction = 0.7", "friction = 9", 1)
    with pytest.raises(cr.CaseError) as info:
        cr.run(text)
    paths = [x["path"] for x in info.value.errors]
    assert "vehicle[1].weight" in paths
    assert any(p.endswith("trajectory.friction") for p in paths), paths


def test_an_unknown_key_suggests_the_nearest(tmp_path, crash):
    p, _ = bad_case(tmp_path, "weight = 3000", "wieght = 3000")
    with pytest.raises(cr.CaseError) as info:
        cr.run(p)
    assert any(x["path"].endswith("wieght") and "weight" in x["rule"] for x in info.value.errors), info.value.errors
    code, _, err = crash("run", p)
    assert code == 2 and err == f"error: {info.value}\n"


def test_a_dict_case_names_the_field():
    import tomllib

    case = tomllib.loads(GOOD)
    case["vehicle"][1]["damage"]["crush"][2] = -4
    with pytest.raises(cr.CaseError) as info:
        cr.run(case)
    assert any(x["path"] == "vehicle[2].damage.crush[3]" and x["value"] == "-4" for x in info.value.errors)


def test_syntax_errors(tmp_path):
    with pytest.raises(cr.CaseError, match="TOML syntax error"):
        cr.run("title = \n[[vehicle]")
    p = tmp_path / "bad.json"
    p.write_text("{not json")
    with pytest.raises(cr.CaseError, match="JSON syntax error") as info:
        cr.run(p)
    assert info.value.errors and info.value.errors[0]["rule"]


def test_missing_file():
    with pytest.raises(FileNotFoundError, match="no-such-case.toml"):
        cr.run("no-such-case.toml")


def test_bad_arguments():
    with pytest.raises(ValueError, match="mode"):
        cr.run(GOOD, mode="fast")
    with pytest.raises(ValueError, match="samples"):
        cr.mc(GOOD, 0)
    with pytest.raises(ValueError, match="impact_sped"):
        cr.mc(EXAMPLES / "uncertain-intersection.toml", 10, outputs=["vehicle[1].impact_sped"])
    with pytest.raises(TypeError):
        cr.run(42)


def test_analysis_of_a_case_without_uncertainty():
    with pytest.raises(cr.CaseError, match="no uncertain inputs"):
        cr.mc(GOOD, 10)
    with pytest.raises(cr.CaseError, match="no uncertain inputs"):
        cr.sensitivity(GOOD)


def test_unknown_vehicle():
    with pytest.raises(ValueError):
        cr.stiffness("xyzzy plugh 1999")

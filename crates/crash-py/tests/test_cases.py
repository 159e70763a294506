"""run, compare, mc, sensitivity, refine and stiffness give what the command
line prints with --json, for every example case (exact: the same doubles
through the same JSON)."""

import json
import sys

import pytest

import crash_revisited as cr
from conftest import EXAMPLES

CASES = sorted(p for p in EXAMPLES.glob("*.toml"))
UNCERTAIN = EXAMPLES / "uncertain-intersection.toml"


def test_there_are_examples():
    assert len(CASES) >= 10


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.name)
def test_run_matches_the_command_line(path, crash_json):
    expected = crash_json("run", path)
    assert cr.run(path) == expected
    assert cr.run(str(path)) == expected
    # The case as its TOML text.
    assert cr.run(path.read_text()) == expected


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.name)
@pytest.mark.parametrize("mode", ["revised", "crash3"])
def test_mode_overrides_like_the_command_line(path, mode, crash_json):
    assert cr.run(path, mode=mode) == crash_json("run", path, "--mode", mode)


@pytest.mark.skipif(sys.version_info < (3, 11), reason="tomllib is Python 3.11+")
@pytest.mark.parametrize("path", CASES, ids=lambda p: p.name)
def test_a_dict_in_the_case_file_schema(path, crash_json):
    import tomllib

    case = tomllib.loads(path.read_text())
    assert cr.run(case) == crash_json("run", path)


def test_a_dict_with_unit_strings(crash_json, tmp_path):
    import tomllib

    case = tomllib.loads((EXAMPLES / "intersection.toml").read_text())
    case["vehicle"][0]["weight"] = f"{case['vehicle'][0]['weight'] * 0.45359237} kg"
    # The same case with the weight in kg gives the same numbers.
    a, b = cr.run(case), cr.run(EXAMPLES / "intersection.toml")
    assert a["vehicles"][0]["impact_speed"] == pytest.approx(b["vehicles"][0]["impact_speed"], rel=1e-12)
    # A .json case file is read as JSON, as the command line does.
    p = tmp_path / "case.json"
    p.write_text(json.dumps(case))
    assert cr.run(p) == crash_json("run", p)


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.name)
def test_compare_matches_the_command_line(path, crash_json):
    assert cr.compare(path) == crash_json("compare", path)


def test_mc_matches_the_command_line(crash_json):
    assert cr.mc(UNCERTAIN, 400, seed=7) == crash_json("mc", UNCERTAIN, "--samples", 400, "--seed", 7)
    names = ["vehicle[1].impact_speed", "restitution.site"]
    assert cr.mc(UNCERTAIN, 300, seed=3, outputs=names, threads=1) == crash_json(
        "mc", UNCERTAIN, "--samples", 300, "--seed", 3, "--outputs", ",".join(names)
    )
    assert cr.mc(UNCERTAIN, 200, outputs="all", inputs_only=True) == crash_json(
        "mc", UNCERTAIN, "--samples", 200, "--all", "--inputs-only"
    )


def test_mc_does_not_depend_on_threads():
    assert cr.mc(UNCERTAIN, 500, seed=11, threads=1) == cr.mc(UNCERTAIN, 500, seed=11, threads=2)


def test_sensitivity_matches_the_command_line(crash_json):
    assert cr.sensitivity(UNCERTAIN) == crash_json("sensitivity", UNCERTAIN)


def test_refine_matches_the_command_line(crash, tmp_path):
    out = tmp_path / "refined.toml"
    code, stdout, err = crash("refine", UNCERTAIN, "--json", "-o", out)
    assert code == 0, err
    expected = json.loads(stdout)
    report, text = cr.refine(UNCERTAIN)
    assert text == out.read_text()
    expected["refined_case"]["path"] = None
    assert report == expected
    # The refined case is a valid case.
    assert cr.run(text)["title"]


def test_stiffness_matches_the_command_line(crash_json):
    assert cr.stiffness("honda civic 2003") == crash_json("stiffness", "honda civic 2003")
    assert cr.stiffness("ford taurus", intercept=4, limit=3) == crash_json(
        "stiffness", "ford taurus", "--intercept", 4, "--limit", 3
    )


def test_template_is_a_case(crash):
    code, out, _ = crash("example")
    assert code == 0 and cr.template() == out
    assert len(cr.run(cr.template())["vehicles"]) == 2


def test_docstrings():
    for f in (cr.run, cr.compare, cr.batch, cr.mc, cr.sensitivity, cr.refine, cr.stiffness):
        assert f.__doc__ and len(f.__doc__) > 40
    assert "errors" in cr.CaseError.__doc__

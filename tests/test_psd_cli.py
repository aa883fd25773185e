"""``porepack psd describe``: the statistics of a sieve table or a law, and its bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from porepack.cli.app import main
from porepack.io.sieve import read_sieve_csv
from porepack.psd import describe, make_psd

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sieve.csv"


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["psd", "describe", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_describe_a_sieve_table(capsys):
    code, out, err = _run(capsys, str(EXAMPLE), "--dim", "3")
    assert code == 0 and err == ""
    expected = describe(read_sieve_csv(EXAMPLE, weight_exponent=3), 3)
    assert "Folk & Ward (1957)" in out and "Trask sorting So" in out
    assert f"{expected['sorting']:.3f} phi" in out and expected["sorting_class"] in out
    assert expected["grade"] in out and "spheres, mass ~ r^3" in out
    code, out, _ = _run(capsys, str(EXAMPLE), "--dim", "3", "--json")
    record = json.loads(out)
    assert code == 0 and record["psd"]["law"] == "sieve"
    for key in ("phi16", "phi84", "sorting", "skewness", "kurtosis", "trask_so", "d10", "cu"):
        assert record[key] == pytest.approx(expected[key], rel=1e-15)


def test_describe_the_phi_normal_law(capsys):
    code, out, _ = _run(
        capsys, "--law", "phi-normal", "--d50", "300", "--sorting", "0.7", "--unit", "um",
        "--dim", "3", "--json",
    )  # fmt: skip
    record = json.loads(out)
    assert code == 0 and record["unit"] == "um"
    assert record["d50"] == pytest.approx(300.0, rel=1e-13)
    assert record["phi50"] == pytest.approx(-math.log2(0.3), abs=1e-12)
    assert record["psd"]["law"] == "lognormal"
    code, out, _ = _run(
        capsys, "--law", "phi-normal", "--d50", "0.3", "--sorting", "0.7", "--truncation", "3"
    )
    assert code == 0 and "phi-normal, d50 0.3, sorting 0.7, truncation 3 (mm)" in out


def test_describe_a_law_by_mu_and_sigma(capsys):
    code, out, _ = _run(capsys, "--mu", "0.2", "--sigma", "0.05", "--json")
    record = json.loads(out)
    expected = describe(make_psd("weighted-normal", 0.2, 0.05), 2)
    assert code == 0 and record["psd"]["law"] == "weighted-normal"
    assert record["d50"] == pytest.approx(expected["d50"], rel=1e-15) == 0.4
    code, out, _ = _run(capsys, "--law", "lognormal", "--mu", "1", "--sigma", "0")
    assert code == 0 and "very well sorted" in out and "kurtosis K_G" in out


BAD = [
    ((), "give a sieve table FILE, or a law"),
    ((str(EXAMPLE), "--mu", "1"), "--mu cannot be used with a sieve table FILE"),
    ((str(EXAMPLE), "--unit", "um"), "--unit cannot be used with a sieve table FILE"),
    (("--law", "phi-normal", "--mu", "1", "--sigma", "0.1"), "given by --d50 and --sorting"),
    (("--law", "lognormal", "--d50", "1"), "lognormal is given by --mu and --sigma, not --d50"),
    (("--law", "phi-normal", "--d50", "0.3"), "--law phi-normal needs --sorting"),
    (("--mu", "1"), "--law weighted-normal needs --sigma"),
    (("--mu", "1", "--sigma", "0.1", "--truncation", "3"), "truncation is an option"),
    (("--law", "lognormal", "--mu", "1", "--sigma", "1", "--truncation", "9"), "<= 8"),
    (("--mu", "1", "--sigma", "0.6"), "mu - 2*sigma > 0"),
    (("no-such-file.csv",), "no-such-file.csv"),
    (("--law", "gamma", "--mu", "1", "--sigma", "0.1"), "invalid choice: 'gamma'"),
    (("--sorting", "-1", "--law", "phi-normal", "--d50", "1"), "must be >= 0"),
    (("--mu", "1", "--sigma", "0.1", "--dim", "4"), "invalid choice: 4"),
]


@pytest.mark.parametrize(("argv", "message"), BAD, ids=[m for _, m in BAD])
def test_bad_input_is_one_line_and_exit_2(capsys, argv, message):
    code, out, err = _run(capsys, *argv)
    assert code == 2 and out == ""
    assert err.startswith("porepack: error: ") and err.count("\n") == 1
    assert message in err


def test_psd_needs_an_action(capsys):
    assert main(["psd"]) == 2
    assert "required" in capsys.readouterr().err

"""The physics replays build exactly the packs they built before the replay refactor.

The digests below were printed by ``python benchmarks/replay_fingerprints.py`` on the code of
commit d69434b (before the replays got one base), with pymunk 7.4.0, pybullet (API
202010061) and mujoco 3.17.0; the script says what each digest covers (pack centres and
radii, rest centres, contacts, unsettled indices, every deterministic ``info`` entry and the
warnings). Another version of an engine may build other packs, so a case whose engine
reports another version is skipped, not failed.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

#: Printed by ``python benchmarks/replay_fingerprints.py`` at commit d69434b.
EXPECTED = {
    "pymunk-frozen-seed1": {
        "n": 32,
        "stop": "height",
        "pack": "13dcf50fa85a5989",
        "rest": "cf42892a20b6bb04",
        "info": "bc6b9da08ac2c6d1",
    },
    "pymunk-frozen-band": {
        "n": 150,
        "stop": "max_grains",
        "pack": "e22b418fe5047961",
        "rest": "e1658b129af0709a",
        "info": "c8d4227e73aba8e8",
    },
    "pymunk-frozen-walls": {
        "n": 30,
        "stop": "max_grains",
        "pack": "3a136020225965be",
        "rest": "7c1f859939375d47",
        "info": "0696f0b238f628cf",
    },
    "pymunk-frozen-sequence": {
        "n": 10,
        "stop": "stream_end",
        "pack": "f444ed7ed36fde24",
        "rest": "dafb2b65b392fa4c",
        "info": "b80d0d1b0e1ba19e",
    },
    "pymunk-frozen-unsettled": {
        "n": 15,
        "stop": "max_grains",
        "pack": "6582745733c88284",
        "rest": "0a40921057336578",
        "info": "e5827c8312cd2146",
    },
    "pymunk-collective-seed1": {
        "n": 30,
        "stop": "max_grains",
        "pack": "8f955fc66c548421",
        "rest": "24aa0ddcb2e4da10",
        "info": "e5e8a4cfff8903c5",
    },
    "pymunk-collective-deep": {
        "n": 80,
        "stop": "max_grains",
        "pack": "f5b9a703d7db19b2",
        "rest": "b82aaaf8a5649cea",
        "info": "91b25f4cd661e6fe",
    },
    "pymunk-collective-walls": {
        "n": 20,
        "stop": "max_grains",
        "pack": "0f1bdb9e668bd0b6",
        "rest": "2bd72ceaadd7eb63",
        "info": "abcec59aacacf6de",
    },
    "pymunk-collective-sequence": {
        "n": 10,
        "stop": "stream_end",
        "pack": "3b967077099ec079",
        "rest": "b85de034a37c7538",
        "info": "0adc93b78e0c68de",
    },
    "bullet-frozen-seed1": {
        "n": 30,
        "stop": "max_grains",
        "pack": "c505578b9ad394ea",
        "rest": "22138a1b69b873b2",
        "info": "541918ab955b0674",
    },
    "bullet-frozen-band": {
        "n": 130,
        "stop": "max_grains",
        "pack": "787030f6703bc5c7",
        "rest": "ec45cbc33b4bcc24",
        "info": "f4b6a0ccfbced43d",
    },
    "bullet-frozen-sequence": {
        "n": 12,
        "stop": "stream_end",
        "pack": "d2579bd3d65498bb",
        "rest": "2d15dc730a0d7fa4",
        "info": "07f87a03cdd5bd47",
    },
    "bullet-frozen-unsettled": {
        "n": 10,
        "stop": "max_grains",
        "pack": "255f2f370da2dae6",
        "rest": "099d6dacbc6358c5",
        "info": "55164e623e812663",
    },
    "bullet-collective-seed1": {
        "n": 20,
        "stop": "max_grains",
        "pack": "5ea20238b4f15888",
        "rest": "c30f7e8eb1974e0d",
        "info": "0137abf20858a9f0",
    },
    "bullet-collective-deep": {
        "n": 80,
        "stop": "max_grains",
        "pack": "26a254b324e8c37d",
        "rest": "9ff7e340910fa083",
        "info": "b4a4530f2b6155cf",
    },
    "bullet-collective-sequence": {
        "n": 12,
        "stop": "stream_end",
        "pack": "045bfa55f52cf7c6",
        "rest": "82fd1d8786bd34ed",
        "info": "d8f8d3d636e87c20",
    },
    "mujoco-frozen-seed1": {
        "n": 30,
        "stop": "max_grains",
        "pack": "04b732ab69d744a0",
        "rest": "bf0f5db1beb20475",
        "info": "95315c7458b6226e",
    },
    "mujoco-frozen-band": {
        "n": 130,
        "stop": "max_grains",
        "pack": "fa4acdd3f2e79c35",
        "rest": "d59364d0f1446b54",
        "info": "d11a5701b508f847",
    },
    "mujoco-frozen-sequence": {
        "n": 12,
        "stop": "stream_end",
        "pack": "3508999f895bf686",
        "rest": "2d15dc730a0d7fa4",
        "info": "794114784f7fc290",
    },
    "mujoco-frozen-unsettled": {
        "n": 10,
        "stop": "max_grains",
        "pack": "32534a514c18bd89",
        "rest": "f4053cf3d2e07aa3",
        "info": "2fae03b6fd5ad40a",
    },
}

#: The engine versions the digests were made with: ``(info key, value)`` by engine.
VERSIONS = {
    "pymunk": ("pymunk_version", "7.4.0"),
    "bullet": ("pybullet_api_version", 202010061),
    "mujoco": ("mujoco_version", "3.17.0"),
}
MODULES = {"pymunk": "pymunk", "bullet": "pybullet", "mujoco": "mujoco"}


def _script() -> ModuleType:
    path = Path(__file__).resolve().parents[1] / "benchmarks" / "replay_fingerprints.py"
    spec = importlib.util.spec_from_file_location("replay_fingerprints", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


SCRIPT = _script()
CASES = {case.name: case for case in SCRIPT.cases()}


def test_every_case_has_its_digests() -> None:
    assert set(CASES) == set(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_the_replay_builds_the_same_pack_bit_for_bit(name: str) -> None:
    case = CASES[name]
    pytest.importorskip(MODULES[case.engine])
    run, warned = SCRIPT.replay_case(case)
    key, version = VERSIONS[case.engine]
    if run.info[key] != version:
        pytest.skip(f"digests made with {key} {version}, not {run.info[key]}")
    assert SCRIPT.fingerprint(run, warned) == EXPECTED[name]

"""Texture sidecars: the input's content hash, and sidecars of older versions read gracefully."""

from __future__ import annotations

import hashlib
import json

import numpy as np
import pytest
import xxhash

import sharprgb.texture.convert as convert_module
from sharprgb.illuminants import get_illuminant
from sharprgb.spaces import get_space
from sharprgb.texture import Options, Target, colorchecker_mosaic, convert_texture, open_texture
from sharprgb.texture.provenance import input_hash
from sharprgb.texture.samples import write_envi, write_spectral_exr

WL = np.arange(400.0, 701.0, 10.0)


@pytest.fixture
def envi(tmp_path):
    return write_envi(tmp_path / "cc.hdr", colorchecker_mosaic(WL, patch=2), WL, "bip")


def _target(folder, name="cc_A_sharp.exr"):
    return Target(get_illuminant("A"), get_space("sharp"), folder / name)


def test_input_hash_is_xxh3_128_of_header_then_raw(envi):
    # independent: the reference xxhash one-shot over the concatenated bytes
    whole = envi.read_bytes() + envi.with_suffix(".raw").read_bytes()
    assert input_hash(open_texture(envi)) == {
        "algorithm": "xxh3_128",
        "hexdigest": xxhash.xxh3_128_hexdigest(whole),
    }


@pytest.mark.parametrize("inline_bytes", [0, 2**30], ids=["hash-thread", "inline"])
def test_sidecar_records_algorithm_and_digest(envi, tmp_path, monkeypatch, inline_bytes):
    monkeypatch.setattr(convert_module, "INLINE_HASH_BYTES", inline_bytes)
    target = _target(tmp_path)
    [row] = convert_texture(open_texture(envi), [target])
    assert row["status"] == "written"
    document = json.loads(target.path.with_suffix(".json").read_text())
    whole = envi.read_bytes() + envi.with_suffix(".raw").read_bytes()
    expected = {"algorithm": "xxh3_128", "hexdigest": xxhash.xxh3_128_hexdigest(whole)}
    assert document["settings"]["input_hash"] == expected
    assert document["input"]["hash"] == expected
    assert "input_sha256" not in document["settings"]


def test_changed_input_is_redone(tmp_path):
    path = write_spectral_exr(tmp_path / "cc.exr", colorchecker_mosaic(WL, patch=2), WL)
    target = _target(tmp_path)
    convert_texture(open_texture(path), [target])
    assert [r["status"] for r in convert_texture(open_texture(path), [target])] == ["skipped"]
    write_spectral_exr(path, colorchecker_mosaic(WL, patch=2, noise=0.05), WL)
    assert [r["status"] for r in convert_texture(open_texture(path), [target])] == ["written"]


@pytest.mark.parametrize(
    "old_settings",
    [
        # a sidecar of sharprgb before the switch: the SHA-256 of the same, unchanged input
        lambda s, sha: {k: v for k, v in s.items() if k != "input_hash"} | {"input_sha256": sha},
        lambda s, sha: s | {"input_hash": {"algorithm": "sha256", "hexdigest": sha}},
        lambda s, sha: s | {"input_hash": "not a record"},
        lambda s, sha: ["not", "settings"],
    ],
)
def test_old_or_odd_sidecar_means_redo_not_crash(envi, tmp_path, old_settings):
    target = _target(tmp_path)
    convert_texture(open_texture(envi), [target])
    sidecar = target.path.with_suffix(".json")
    document = json.loads(sidecar.read_text())
    sha = hashlib.sha256(envi.read_bytes() + envi.with_suffix(".raw").read_bytes()).hexdigest()
    document["settings"] = old_settings(document["settings"], sha)
    sidecar.write_text(json.dumps(document))
    [row] = convert_texture(open_texture(envi), [target], Options())
    assert row["status"] == "written"
    assert json.loads(sidecar.read_text())["settings"]["input_hash"]["algorithm"] == "xxh3_128"


def test_sidecar_that_is_not_json_means_redo(envi, tmp_path):
    target = _target(tmp_path)
    convert_texture(open_texture(envi), [target])
    target.path.with_suffix(".json").write_text("{ half a sidecar")
    assert [r["status"] for r in convert_texture(open_texture(envi), [target])] == ["written"]

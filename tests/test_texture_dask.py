"""The Dask path: a 2-worker LocalCluster makes the same files as the local loop, and resumes."""

from __future__ import annotations

import numpy as np
import OpenImageIO as oiio

from sharprgb.illuminants import get_illuminant
from sharprgb.spaces import get_space
from sharprgb.texture import Options, colorchecker_mosaic, paint_gradient
from sharprgb.texture.batch import expand_inputs, failures, plan_targets, run_dask, run_local
from sharprgb.texture.samples import write_envi, write_spectral_exr

WL = np.arange(400.0, 701.0, 10.0)


def _pixels(path):
    image = oiio.ImageInput.open(str(path))
    pixels = image.read_image(0, 0, 0, 3, oiio.FLOAT)
    image.close()
    return pixels


def test_local_cluster_matches_local_loop_and_resumes(tmp_path):
    folder = tmp_path / "in"
    for i in range(3):
        cube = colorchecker_mosaic(WL, patch=2, seed=i)
        write_spectral_exr(folder / f"cc{i}.exr", cube, WL)
    write_envi(folder / "grad.hdr", paint_gradient(WL, 12, 3), WL, "bsq")
    (folder / "broken.hdr").write_text("ENVI\nsamples = 2\n")
    files = expand_inputs([folder])
    lights = [get_illuminant("A"), get_illuminant("FL2")]
    spaces = [get_space("sharp")]
    options = Options(pixel_type="float", chunk_rows=3)

    local_rows = run_local(plan_targets(files, lights, spaces, tmp_path / "local"), options, False)
    plan = plan_targets(files, lights, spaces, tmp_path / "dask")
    dashboards = []
    rows = run_dask(
        plan, options, workers=2, processes=False, show_progress=False, on_start=dashboards.append
    )
    assert dashboards and dashboards[0].startswith("http")
    assert [(r["file"], r["status"]) for r in rows] == [
        (r["file"], r["status"]) for r in local_rows
    ]
    assert [r["file"].rsplit("/", 1)[-1] for r in failures(rows)] == ["broken.hdr"]
    written = [r for r in rows if r["status"] == "written"]
    assert len(written) == 8
    for row in written:
        twin = tmp_path / "local" / row["output"].rsplit("/", 1)[-1]
        np.testing.assert_array_equal(_pixels(row["output"]), _pixels(twin))

    again = run_local(plan, options, False)
    assert {r["status"] for r in again} == {"skipped", "failed"}


def test_existing_scheduler_and_lazy_arrays(tmp_path):
    """``--dask ADDRESS``: a running scheduler; the lazy product equals the written texels."""
    from dask.distributed import Client, LocalCluster

    from sharprgb.texture import open_texture, texel_matrix

    path = write_envi(tmp_path / "cc.hdr", colorchecker_mosaic(WL, patch=2), WL, "bil")
    plan = plan_targets([path], [get_illuminant("FL11")], [get_space("acescg")], tmp_path / "o")
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        rows = run_dask(
            plan, Options(pixel_type="float"), cluster.scheduler_address, show_progress=False
        )
        assert [r["status"] for r in rows] == ["written"]
        source = open_texture(path)
        matrix = texel_matrix(source, get_illuminant("FL11"), get_space("acescg"))
        with Client(cluster):
            lazy = matrix.apply_lazy(source, rows=3)
            assert lazy.chunks == ((3, 3, 2), (12,), (3,))
            np.testing.assert_array_equal(lazy.compute(), _pixels(rows[0]["output"]))


def test_cli_dask_address_and_folder_after_the_flag(tmp_path, capsys):
    from dask.distributed import LocalCluster

    from sharprgb.cli import main

    folder = tmp_path / "in"
    write_spectral_exr(folder / "cc.exr", colorchecker_mosaic(WL, patch=1), WL)
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        out = tmp_path / "out"
        argv = ["texture", "-i", "A", "--out-dir", str(out), "--dask"]
        assert main([*argv, cluster.scheduler_address, str(folder)]) == 0
        assert f"Dask: {cluster.scheduler_address}" in capsys.readouterr().err
        assert (out / "cc_A_sharp.exr").exists()


def test_cli_dask_flag_then_folder_is_a_local_cluster(tmp_path, monkeypatch):
    """`--dask FOLDER`: argparse gives FOLDER to --dask; the command takes it as an input."""
    import sharprgb.texture.batch as batch
    from sharprgb.cli import main

    folder = tmp_path / "in"
    write_spectral_exr(folder / "cc.exr", colorchecker_mosaic(WL, patch=1), WL)
    calls = []

    def fake_run_dask(plan, options, address, workers, **kwargs):
        calls.append((address, workers, [p.name for p in plan]))
        return run_local(plan, options, False)

    monkeypatch.setattr(batch, "run_dask", fake_run_dask)
    out = tmp_path / "out"
    assert main(["texture", "-i", "A", "--out-dir", str(out), "--dask", str(folder), "-q"]) == 0
    assert calls == [(None, 2, ["cc.exr"])]
    assert (out / "cc_A_sharp.exr").exists()

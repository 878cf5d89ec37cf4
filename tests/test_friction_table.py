"""Friction tables: storage, parallel build, cache, CLI, and the thesis trends on the default card."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from formsim.friction import table as ft
from tests.naive import friction as naive

CARD = "models/tribosystems/dc06_n6130.toml"


@pytest.fixture(scope="module")
def tribo():
    return naive.synthetic_tribosystem(n=128)


@pytest.fixture(scope="module")
def small(tribo):
    return ft.build_table(tribo, [1.0, 10.0, 40.0], [0.0, 0.1, 0.3], workers=1)


def test_default_grid():
    p, e = ft.default_pressures_MPa(), ft.default_strains()
    assert p.size == 30 and p[0] == 0.5 and p[-1] == 100.0 and np.all(np.diff(p) > 0)
    # log-spaced (dense at low pressure), rounded to 3 significant digits
    np.testing.assert_allclose(np.log(p), np.linspace(np.log(0.5), np.log(100.0), 30), atol=5e-3)
    assert e.tolist() == pytest.approx([0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4])


def test_table_matches_point_evaluations(tribo, small):
    from formsim.friction.boundary import evaluate

    r = evaluate(tribo, 10.0, 0.1)
    assert small.mu[1, 1] == pytest.approx(r.mu, abs=1e-12)
    assert small.alpha[1, 1] == pytest.approx(r.alpha, abs=1e-12)
    assert small.pocket_depth_mm[1, 1] == pytest.approx(r.pocket_depth_mm, abs=1e-15)
    assert small.provenance["card_hash"] == tribo.hash
    assert small.provenance["grid"]["pressure_MPa"] == [1.0, 10.0, 40.0]
    assert small.interpolate("mu", 10.0, 0.1) == pytest.approx(small.mu[1, 1])
    mid = small.interpolate("alpha", 5.5, 0.05)
    assert min(small.alpha[:2, :2].ravel()) <= mid <= max(small.alpha[:2, :2].ravel())


def test_save_load_roundtrip(tmp_path, small):
    path = tmp_path / "t.npz"
    small.save(path)
    back = ft.load(path)
    for name in ("pressure_MPa", "strain") + ft.FIELDS:
        np.testing.assert_array_equal(getattr(back, name), getattr(small, name))
    assert back.provenance == json.loads(json.dumps(small.provenance, default=str))
    with np.load(path) as data:
        assert {"pressure_MPa", "strain", "mu", "alpha", "alpha_load", "alpha_slide",
                "pocket_volume_mm", "pocket_depth_mm", "provenance_json"} <= set(data.files)
    np.savez(tmp_path / "other.npz", x=np.zeros(2))
    with pytest.raises(ValueError):
        ft.load(tmp_path / "other.npz")


def test_processes_give_the_serial_result(tribo, small):
    par = ft.build_table(tribo, [1.0, 10.0, 40.0], [0.0, 0.1, 0.3], workers=2)
    np.testing.assert_array_equal(par.mu, small.mu)
    np.testing.assert_array_equal(par.alpha, small.alpha)
    assert par.provenance["execution"].startswith("processes")


def test_cache_reuses_and_keys_on_inputs(tmp_path, tribo, monkeypatch):
    calls = []
    real = ft.build_table

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(ft, "build_table", counting)
    monkeypatch.setenv("FORMSIM_CACHE", str(tmp_path))
    a = ft.get_table(tribo, [2.0, 20.0], [0.0, 0.2], workers=1)
    b = ft.get_table(tribo, [2.0, 20.0], [0.0, 0.2], workers=1)
    assert len(calls) == 1 and np.array_equal(a.mu, b.mu)
    assert len(list(tmp_path.glob("friction_*.npz"))) == 1
    other = naive.synthetic_tribosystem(n=128, shape_factor_chi=0.6)
    assert ft.cache_key(other, [2.0, 20.0], [0.0, 0.2]) != ft.cache_key(tribo, [2.0, 20.0], [0.0, 0.2])
    assert ft.cache_key(tribo, [2.0, 20.0], [0.0, 0.3]) != ft.cache_key(tribo, [2.0, 20.0], [0.0, 0.2])


def test_dask_client_runs_grid_points_as_tasks(tribo, small):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as client:
        t = ft.build_table(tribo, [1.0, 10.0, 40.0], [0.0, 0.1, 0.3], client)
    np.testing.assert_array_equal(t.mu, small.mu)
    assert t.provenance["execution"].startswith("dask")


def test_bad_grids_are_rejected(tribo):
    with pytest.raises(ValueError):
        ft.build_table(tribo, [5.0, 1.0], [0.0])
    with pytest.raises(ValueError):
        ft.build_table(tribo, [1.0], [-0.1, 0.0])


def test_plot(tmp_path, small):
    from formsim.output.friction_plots import plot_friction_table

    plot_friction_table(small.pressure_MPa, small.strain, small.mu, small.alpha, tmp_path / "fig.png")
    assert (tmp_path / "fig.png").stat().st_size > 10_000


@pytest.fixture(scope="module")
def default_tribo():
    from formsim.friction import load_tribosystem

    return load_tribosystem(Path(__file__).resolve().parents[1] / CARD)


@pytest.fixture(scope="module")
def default_table(default_tribo):
    return ft.build_table(default_tribo, [1.0, 3.0, 10.0, 20.0, 40.0, 60.0], [0.0, 0.1, 0.2, 0.3], workers=1)


def test_sliding_across_the_grinding_lay_ploughs_more(default_tribo):
    from formsim.friction.boundary import evaluate

    # the default tool has its lay along x (Peklenik gamma 6): patches are long in x
    for p in (5.0, 20.0, 60.0):
        along, across = evaluate(default_tribo, p, 0.0, 0.0), evaluate(default_tribo, p, 0.0, 90.0)
        assert along.attack_angle_rad < across.attack_angle_rad and along.mu < across.mu


def test_thesis_trends_on_the_default_tribosystem(default_table):
    t = default_table
    # Hol (2013) Fig. 2.8 / 4.24: mu between 0.08 and 0.25 over 1-60 MPa
    assert np.all((t.mu > 0.08) & (t.mu < 0.25))
    # falling with pressure (strain 0) and with strain (every pressure). Below about 5 MPa the
    # grid holds only 20-120 patches and mu scatters by +-0.01 between surface seeds, so the
    # pressure trend is checked as a whole there and point by point from 3 MPa on
    assert t.mu[-1, 0] < t.mu[0, 0] - 0.01
    assert np.polyfit(np.log(t.pressure_MPa), t.mu[:, 0], 1)[0] < 0.0
    assert np.all(np.diff(t.mu[1:, 0]) < 0.0)
    assert np.all(t.mu[:, -1] < t.mu[:, 0] - 0.01)
    assert np.all(np.diff(t.mu, axis=1) < 0.005)  # non-smooth by the deterministic patches, no rise
    # alpha in [0, 1], rising with pressure and strain
    assert np.all((t.alpha > 0.0) & (t.alpha <= 1.0))
    assert np.all(np.diff(t.alpha, axis=0) >= 0.0) and np.all(np.diff(t.alpha, axis=1) >= 0.0)
    # sliding raises the real contact area by about 3 (section 4.4.4: factor 3 measured)
    ratio = t.alpha_slide[:, 0] / t.alpha_load[:, 0]
    assert np.all((ratio > 2.0) & (ratio < 4.0)) and 2.5 < np.mean(ratio) < 3.8
    # pockets shrink as the contact grows
    assert np.all(np.diff(t.pocket_volume_mm[:, 0]) < 0.0)


def run_cli(*args, env=None):
    return subprocess.run([sys.executable, "-m", "formsim", "friction-table", *args], capture_output=True,
                          text=True, env=env)


def test_cli_writes_npz_and_exports(tmp_path, root):
    import os

    env = dict(os.environ, FORMSIM_CACHE=str(tmp_path / "cache"))
    out = tmp_path / "t.npz"
    r = run_cli(str(root / CARD), "--out", str(out), "--pressures", "2,20", "--strains", "0,0.2",
                "--workers", "1", "--quiet", env=env)
    assert r.returncode == 0, r.stderr
    t = ft.load(out)
    assert t.pressure_MPa.tolist() == [2.0, 20.0] and t.mu.shape == (2, 2)
    r = run_cli(str(root / CARD), "--out", str(tmp_path / "t.csv"), "--pressures", "2,20", "--strains", "0,0.2",
                "--format", "csv", "--quiet", env=env)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in tmp_path.glob("t*.csv")) == ["t.csv"]  # all strains in the file named
    rows = [line.split(",") for line in (tmp_path / "t.csv").read_text().splitlines() if not line.startswith("#")]
    strain_02 = [r for r in rows[1:] if r[1] == "0.2"]
    assert len(strain_02) == 2 * 2  # pressures x speeds
    assert float(strain_02[-1][4]) == pytest.approx(t.mu[1, 1], rel=5e-4)  # mu written with 4 digits


@pytest.mark.parametrize("args,key", [(["--pressures", "5,1"], "--pressures"),
                                      (["--strains", "a,b"], "--strains"),
                                      (["--set", "model.connectivity=\"diagonal\""], "connectivity")])
def test_cli_bad_input_is_one_line_exit_2(tmp_path, root, args, key):
    r = run_cli(str(root / CARD), "--out", str(tmp_path / "x.npz"), "--quiet", *args)
    assert r.returncode == 2
    assert key in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_card_hash_follows_contents_not_paths(tmp_path, root):
    import shutil

    from formsim.friction import load_tribosystem

    card = root / CARD
    a = load_tribosystem(card)
    # the same card in another folder, pointing at the same files by absolute paths
    text = card.read_text()
    for rel in ("../dc06.toml", "../surfaces/dc06_edt_calibrated.toml", "../surfaces/tool_ground_calibrated.toml",
                "../lubricants/n6130.toml"):
        assert f'"{rel}"' in text, rel
        text = text.replace(f'"{rel}"', f'"{(card.parent / rel).resolve()}"')
    (tmp_path / "copy.toml").write_text(text)
    assert load_tribosystem(tmp_path / "copy.toml").hash == a.hash
    # a changed model value or a changed referenced card changes it
    assert load_tribosystem(card, ["model.shape_factor_chi=0.7"]).hash != a.hash
    shutil.copy(root / "models/dc06.toml", tmp_path / "m.toml")
    (tmp_path / "m.toml").write_text((tmp_path / "m.toml").read_text().replace("sigma_f0 = 101.47", "sigma_f0 = 110.0"))
    changed = load_tribosystem(card, [f'material.card="{tmp_path / "m.toml"}"'])
    assert changed.hash != a.hash and changed.sigma_y0_MPa > a.sigma_y0_MPa

"""The user's surface: CLI errors, a short run and a short compare end to end."""

import json

import numpy as np
import pytest

from mjctl import trajectory
from mjctl.cli import main


def _err(capsys, argv):
    code = main(argv)
    err = capsys.readouterr().err.strip()
    assert code == 2 and err.startswith("mjctl: error:") and "\n" not in err
    return err


def test_bad_input_is_one_line_errors(capsys):
    assert "known tasks" in _err(capsys, ["run", "perch.nope", "--controller", "asocc"])
    assert "known controllers" in _err(capsys, ["run", "perch.case1", "--controller", "lqr"])
    assert "unknown --set key" in _err(capsys, ["run", "perch.case1", "--controller", "asocc", "--set", "wall.x=1"])
    assert "wn" in _err(capsys, ["run", "perch.case1", "--controller", "asocc", "--gain", "wn=-3"])
    assert "--trials" in _err(capsys, ["compare", "perch.case1", "--controllers", "asocc", "--trials", "0"])


def test_run_writes_a_trajectory(tmp_path, short_overrides, capsys):
    out = tmp_path / "run.npz"
    sets = sum((["--set", s] for s in short_overrides), [])
    assert main(["run", "perch.case2", "--controller", "socc", "--seed", "4", "-o", str(out), *sets]) == 0
    arrays, meta = trajectory.load(out)
    assert meta["seed"] == 4 and meta["controller"] == "socc" and meta["status"] in ("completed", "time_limit")
    assert "<mujoco" in meta["model_xml"]
    import hashlib

    from mjctl import assets

    assert set(meta["asset_hashes"]) == {"scenes/perch_wall.xml", "quadrotor/model.xml", "quadrotor/params.toml"}
    for rel, digest in meta["asset_hashes"].items():
        assert hashlib.sha256(assets.path(*rel.split("/")).read_bytes()).hexdigest() == digest
    for key in ("truth/arm_contact", "truth/contact_force", "err/pitch", "obs/position", "ref/pitch"):
        assert key in arrays and arrays[key].shape[0] == arrays["time"].shape[0]


def test_compare_end_to_end(tmp_path, short_overrides, capsys):
    out = tmp_path / "study"
    js = tmp_path / "r.json"
    sets = sum((["--set", s] for s in short_overrides), [])
    code = main(["compare", "perch.case2", "--controllers", "asocc,socc", "--trials", "3", "--seed", "10",
                 "--workers", "2", "-o", str(out), "--json", str(js), "--quiet", *sets])
    assert code == 0
    printed = capsys.readouterr().out
    assert "Table 1" in printed and "Table 2" in printed and "P4" in printed
    result = json.loads(js.read_text())
    assert result["task"] == "perch.case2" and result["trials"] == 3 and result["seed"] == 10
    for c in ("asocc", "socc"):
        r = result["results"][c]
        assert isinstance(r["failed"], int) and 0 <= r["failed"] <= 3
        assert set(r["metrics"]) == {"x", "y", "z", "roll", "pitch", "yaw"}
        for ch in r["metrics"].values():
            assert set(ch) == {"IAE", "ISE", "ITAE", "MSE", "RMSE"}
            assert all(v["mean"] is None or np.isfinite(v["mean"]) for v in ch.values())
        files = sorted((out / c).glob("trial_*.npz"))
        assert [f.name for f in files] == ["trial_00010.npz", "trial_00011.npz", "trial_00012.npz"]
    assert (out / "metrics.csv").read_text().count("\n") == 1 + 6
    assert (out / "fig_states.png").stat().st_size > 1000 and (out / "fig_observer.png").exists()


def test_a_failing_trial_never_loses_the_others(tmp_path, short_overrides, monkeypatch):
    from mjctl import runner, study

    real = runner.run_batch

    def flaky(scenario, controller, seeds, **kw):
        if 21 in list(seeds):
            raise RuntimeError("injected failure")
        return real(scenario, controller, seeds, **kw)

    monkeypatch.setattr(study, "run_batch", flaky)
    summary = study.compare("perch.case1", ["socc"], 3, seed=20, out_dir=tmp_path, overrides=short_overrides,
                            progress=False)
    counts = summary["results"]["socc"]["status_counts"]
    assert counts.get("error") == 1 and sum(counts.values()) == 3
    rows = (tmp_path / "metrics.csv").read_text().splitlines()
    assert len(rows) == 4 and "injected failure" in rows[2]


def test_cli_list(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "perch.case2" in out and "asocc" in out


@pytest.mark.parametrize("task,controller", [("perch.case1", "asocc"), ("carrier.experiment2", "ptc_dobp")])
def test_bench_runs_and_reports_the_contract(tmp_path, capsys, task, controller):
    js = tmp_path / "bench.json"
    assert main(["bench", "--task", task, "--controller", controller, "--trials", "2", "--duration", "1.0",
                 "--json", str(js)]) == 0
    r = json.loads(js.read_text())
    for key in ("bare_steps_per_s", "batch_steps_per_s", "episode_steps_per_s", "batch_over_bare", "episode_over_bare"):
        assert r[key] > 0
    assert r["task"] == task and r["trials"] == 2
    assert r["batch_over_bare"] == pytest.approx(r["batch_steps_per_s"] / r["bare_steps_per_s"])
    assert "b/a" in capsys.readouterr().out


def test_a_study_on_a_dask_cluster_equals_the_same_study_in_process(tmp_path, short_overrides):
    """--scheduler local (a loopback LocalCluster, files shipped back to the client) and one
    process with another batch split give the same trials, bit for bit."""
    pytest.importorskip("distributed")
    from mjctl import study

    kw = dict(trials=3, seed=5, overrides=short_overrides, progress=False)
    study.compare("perch.case2", ["tsmc"], out_dir=tmp_path / "one", batch_size=3, **kw)
    study.compare("perch.case2", ["tsmc"], out_dir=tmp_path / "dask", batch_size=1, scheduler="local", workers=2, **kw)
    assert (tmp_path / "one" / "metrics.csv").read_text() == (tmp_path / "dask" / "metrics.csv").read_text()
    for seed in (5, 6, 7):
        a, _ = trajectory.load(tmp_path / "one" / "tsmc" / f"trial_{seed:05d}.npz")
        b, _ = trajectory.load(tmp_path / "dask" / "tsmc" / f"trial_{seed:05d}.npz")
        assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def test_an_unreachable_scheduler_is_a_one_line_error(capsys, short_overrides):
    pytest.importorskip("distributed")
    err = _err(capsys, ["compare", "perch.case1", "--controllers", "socc", "--trials", "1", "--quiet",
                        "--scheduler", "tcp://127.0.0.1:9"])
    assert "cannot reach a Dask scheduler" in err

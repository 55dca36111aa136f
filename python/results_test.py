# posebench.load_results and posebench.gate against the CLI's results file and gate verdicts.
import copy
import json
import subprocess

import pytest

import posebench
from conftest import posebench_bin


def test_load_results_reads_the_cli_file_unchanged(cli_results):
    path, cli = cli_results
    assert posebench.load_results(path) == cli
    renamed = posebench.load_results(f"{path}:SimBOP=Other")
    assert [m["name"] for m in renamed["methods"]].count("Other") == 1


def test_gate_passes_on_equal_results_and_fails_on_a_drop(cli_results, tmp_path):
    path, cli = cli_results
    verdict = posebench.gate(path, cli)
    assert verdict["passed"] and verdict["verdict"] == "pass" and verdict["failing"] == []
    assert posebench.gate(cli, cli, exact=True)["passed"]

    worse = copy.deepcopy(cli)
    worse["methods"][0]["summary"]["ALL"]["adds_auc"] -= 3.0
    verdict = posebench.gate(cli, worse, metrics=["adds_auc"])
    assert not verdict["passed"] and verdict["exit_code"] == 1
    failing = verdict["failing"]
    assert [(c["method"], c["object"], c["metric"]) for c in failing] == [
        (cli["methods"][0]["name"], "ALL", "adds_auc")]
    assert failing[0]["delta"] == pytest.approx(-3.0)
    # The same verdict as the CLI's --json.
    worse_path = tmp_path / "worse.json"
    worse_path.write_text(json.dumps(worse))
    cli_run = subprocess.run([posebench_bin(), "gate", "--baseline", path, "--current",
                              str(worse_path), "--metric", "adds_auc", "--json", "--quiet"],
                             capture_output=True, text=True)
    assert cli_run.returncode == 1
    cli_verdict = json.loads(cli_run.stdout)
    ours = posebench.gate(path, str(worse_path), metrics=["adds_auc"])
    assert {k: v for k, v in ours.items() if k not in ("passed", "failing")} == cli_verdict
    # A floor, as --floor takes it.
    assert not posebench.gate(cli, cli, floors=["adds_auc>=100.5"])["passed"]
    # The significance options, as --require-significance and --min-detectable take them.
    cli_run = subprocess.run([posebench_bin(), "gate", "--baseline", path, "--current",
                              str(worse_path), "--metric", "adds_auc", "--require-significance",
                              "--min-detectable", "--json", "--quiet"],
                             capture_output=True, text=True)
    assert cli_run.returncode in (0, 1), cli_run.stderr
    ours = posebench.gate(path, str(worse_path), metrics=["adds_auc"], require_significance=True,
                          min_detectable=True)
    assert {k: v for k, v in ours.items() if k not in ("passed", "failing")} == \
        json.loads(cli_run.stdout)
    # The family-wise correction, as --correction takes it.
    for name in ("bonferroni", "none"):
        cli_run = subprocess.run([posebench_bin(), "gate", "--baseline", path, "--current",
                                  str(worse_path), "--metric", "adds_auc",
                                  "--require-significance", "--correction", name, "--json",
                                  "--quiet"], capture_output=True, text=True)
        assert cli_run.returncode in (0, 1), cli_run.stderr
        ours = posebench.gate(path, str(worse_path), metrics=["adds_auc"],
                              require_significance=True, correction=name)
        assert {k: v for k, v in ours.items() if k not in ("passed", "failing")} == \
            json.loads(cli_run.stdout)
        assert ours["settings"]["correction"] == name
    with pytest.raises(ValueError, match="correction='sidak': expected 'holm'"):
        posebench.gate(cli, cli, correction="sidak")
    with pytest.raises(TypeError, match="correction: expected a str"):
        posebench.gate(cli, cli, correction=1)


def test_unusable_results_raise_input_errors(cli_results, tmp_path):
    path, cli = cli_results
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema": "posebench.results/9"}')
    with pytest.raises(posebench.InputError, match="bad.json"):
        posebench.load_results(str(bad))
    broken = copy.deepcopy(cli)
    del broken["methods"][0]["name"]
    with pytest.raises(posebench.InputError, match=r"current.*methods\[0\]"):
        posebench.gate(cli, broken)
    with pytest.raises(posebench.InputError, match="max_drop"):
        posebench.gate(cli, cli, max_drop=-1.0)
    with pytest.raises(posebench.InputError, match="metrics: unknown metric 'adds'x"):
        posebench.gate(cli, cli, metrics=["adds'x"])


def _with_bop19(results, bowl_mssd=0.68):
    """results with a bop19 record (evaluate --metrics bop19's) on every method."""
    out = copy.deepcopy(results)

    def metric(all_ar, bowl):
        return {"average_recall": all_ar, "thresholds": [0.05], "settings": 1,
                "recalls": [all_ar], "tp_counts": [3], "targets": 5,
                "objects": {"1": {"average_recall": 0.7, "targets": 2},
                            "13": {"average_recall": bowl, "targets": 3}}}

    for m in out["methods"]:
        m["bop19"] = {"image_width": 640.0, "max_sym_disc_step": 0.01, "images": 2,
                      "average_recall": None, "time_per_image_s": -1.0,
                      "metrics": {"mssd": metric(0.7, bowl_mssd), "mspd": metric(0.8, 0.8)},
                      "estimates": []}
    return out


def test_gate_bop19_keywords_config_and_cli_agree(cli_results, tmp_path):
    _, cli = cli_results
    base, worse = _with_bop19(cli), _with_bop19(cli, bowl_mssd=0.65)  # 024_bowl AR_MSSD -3 points
    base_path, worse_path = tmp_path / "bop_base.json", tmp_path / "bop_worse.json"
    base_path.write_text(json.dumps(base))
    worse_path.write_text(json.dumps(worse))
    # bop_max_drop gates every AR of the baseline, on ALL and per object (024_bowl fails, limit 2).
    verdict = posebench.gate(base, worse, metrics=["adds_auc"], bop_max_drop=1.0)
    failing = {(c["object"], c["metric"]) for c in verdict["failing"]}
    assert ("024_bowl", "ar_mssd") in failing and not verdict["passed"]
    assert verdict["settings"]["bop_max_drop"] == 1.0
    assert posebench.gate(base, worse, metrics=["adds_auc"], bop_max_drop=1.0,
                          bop_per_object_max_drop=3.0)["passed"]
    # The BOP19 ARs as metrics; config keys; keywords over the config, as flags over --config.
    config = {"metrics": ["ar_mssd"], "bop_per_object_max_drop": 3.0}
    assert posebench.gate(base, worse, config=config)["passed"]
    ours = posebench.gate(str(base_path), str(worse_path), config=config,
                          bop_per_object_max_drop=2.5)
    assert not ours["passed"]
    assert {(c["object"], c["metric"], c["limit"]) for c in ours["failing"]} == {
        ("024_bowl", "ar_mssd", 2.5)}  # in every method of the file
    config_path = tmp_path / "gate.json"
    config_path.write_text(json.dumps(config))
    cli_run = subprocess.run([posebench_bin(), "gate", "--baseline", str(base_path), "--current",
                              str(worse_path), "--config", str(config_path),
                              "--bop-per-object-max-drop", "2.5", "--json", "--quiet"],
                             capture_output=True, text=True)
    assert cli_run.returncode == 1, cli_run.stderr
    assert {k: v for k, v in ours.items() if k not in ("passed", "failing")} == \
        json.loads(cli_run.stdout)
    assert not posebench.gate(base, worse, metrics=["adds_auc"],
                              floors=["024_bowl:ar_mssd>=66"])["passed"]
    with pytest.raises(posebench.InputError, match="bop_max_drop"):
        posebench.gate(base, worse, bop_max_drop=-1.0)
    with pytest.raises(posebench.InputError, match="ar_vsd of object 'ALL': missing"):
        posebench.gate(base, worse, metrics=["ar_vsd"])

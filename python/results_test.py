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

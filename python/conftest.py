# Shared fixtures of the posebench module tests (run through CTest: python/CMakeLists.txt sets
# PYTHONPATH to the build tree's python/ folder and POSEBENCH_BIN to the posebench binary).
import json
import os
import subprocess

import pytest


def posebench_bin():
    return os.environ.get("POSEBENCH_BIN", "posebench")


def run_cli(*args):
    """Runs the posebench binary; returns its CompletedProcess (raises on a non-zero exit)."""
    return subprocess.run([posebench_bin(), *args], check=True, capture_output=True, text=True)


@pytest.fixture(scope="session")
def synth_dataset(tmp_path_factory):
    """A small synthetic dataset written by the CLI (posebench synth) and its methods."""
    root = tmp_path_factory.mktemp("synth") / "ds"
    run_cli("synth", "--out", str(root), "--scenes", "2", "--frames", "20", "--keyframe-step", "4")
    with open(root / "synth.json") as f:
        synth = json.load(f)
    # synth.json's specs are relative to the dataset root ("./results_..."): make them absolute.
    specs = {m["name"]: m["spec"].split("=", 1)[1].replace("./", f"{root}/") for m in synth["methods"]}
    return str(root), specs


@pytest.fixture(scope="session")
def cli_results(synth_dataset, tmp_path_factory):
    """The CLI's results file for every method of the synthetic dataset: (path, content)."""
    root, specs = synth_dataset
    out = tmp_path_factory.mktemp("cli") / "results.json"
    args = ["evaluate", "--dataset", root, "--quiet", "--out", str(out)]
    for name, spec in specs.items():
        args += ["--method", f"{name}={spec}"]
    run_cli(*args)
    with open(out) as f:
        return str(out), json.load(f)

# posebench.evaluate, Dataset and predict against the CLI on the synthetic dataset
# (posebench synth): the same numbers, and the vectorised errors equal the CLI's per instance.
import os

import numpy as np
import pytest

import posebench


def without_provenance(results):
    return {k: v for k, v in results.items() if k != "provenance"}


def test_evaluate_gives_the_cli_numbers(synth_dataset, cli_results):
    root, specs = synth_dataset
    _, cli = cli_results
    results = posebench.evaluate(root, specs, threads=1)
    assert without_provenance(results) == without_provenance(cli)
    p = results["provenance"]
    assert p["posebench_version"] == posebench.__version__ == cli["provenance"]["posebench_version"]
    assert p["command_line"].startswith("python: posebench.evaluate(")
    assert p["frame_list_sha256"] == cli["provenance"]["frame_list_sha256"]


def test_vectorised_errors_equal_the_cli_per_instance(synth_dataset, cli_results):
    root, specs = synth_dataset
    _, cli = cli_results
    dataset = posebench.Dataset(root)
    models = dataset.models()
    for method in cli["methods"]:
        spec = f"{method['name']}={specs[method['name']]}"
        by_frame = {}
        for rec in method["instances"]:
            if rec["status"] == "matched":
                frame = f"{rec['scene']:04d}/{rec['frame']:06d}"
                by_frame.setdefault(frame, []).append(rec)
        objs, r_est, t_est, r_gt, t_gt, records, k = [], [], [], [], [], [], None
        for frame, recs in sorted(by_frame.items()):
            gt = dataset.ground_truth(frame)
            est = dataset.estimates(spec, frame)
            k = gt["K"]
            for rec in recs:
                # Instances whose class has exactly one valid estimate in the frame: no
                # duplicate policy to reproduce.
                ei = [i for i, o in enumerate(est["objects"]) if o == rec["object"]]
                gi = [i for i, o in enumerate(gt["objects"]) if o == rec["object"]]
                if len(ei) != 1 or len(gi) != 1 or not est["valid"][ei[0]]:
                    continue
                objs.append(rec["object"])
                r_est.append(est["R"][ei[0]])
                t_est.append(est["t"][ei[0]])
                r_gt.append(gt["R"][gi[0]])
                t_gt.append(gt["t"][gi[0]])
                records.append(rec)
        assert len(records) > 10, method["name"]
        args = (np.array(r_est), np.array(t_est), np.array(r_gt), np.array(t_gt))
        cli_value = lambda key: np.array([r[key] for r in records])  # noqa: E731
        np.testing.assert_allclose(models.add(objs, *args), cli_value("add"), rtol=1e-9)
        np.testing.assert_allclose(models.adds(objs, *args), cli_value("adds"), rtol=1e-9)
        np.testing.assert_allclose(models.proj_err(objs, k, *args), cli_value("proj_err_px"),
                                   rtol=1e-9)
        np.testing.assert_allclose(posebench.rot_err_deg(args[0], args[2]),
                                   cli_value("rot_err_deg"), rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(posebench.trans_err(args[1], args[3]),
                                   cli_value("trans_err_m"), rtol=1e-9)


def test_per_object_auc_of_the_vectorised_errors_equals_the_summary(cli_results):
    _, cli = cli_results
    method = cli["methods"][0]
    for obj, row in method["summary"].items():
        if obj == "ALL":
            continue
        adds = np.array([np.inf if r["adds"] is None else r["adds"] for r in method["instances"]
                         if r["object"] == obj])
        assert posebench.auc(adds) * 100 == pytest.approx(row["adds_auc"], abs=1e-12)


def test_predict_replays_a_dump_as_evaluate_reads_it(synth_dataset):
    root, specs = synth_dataset
    names = [p["name"] for p in posebench.predictors()]
    assert "bop" in names and "temporal_smoother" in names
    path = specs["SimBOP"].split(":", 1)[1]
    frames = posebench.predict(root, "bop", {"path": path})
    dataset = posebench.Dataset(root)
    assert [f["frame"] for f in frames] == dataset.frames()
    est = dataset.estimates(f"SimBOP={specs['SimBOP']}", frames[0]["frame"])
    assert frames[0]["objects"] == est["objects"]
    np.testing.assert_array_equal(frames[0]["t"], est["t"])


def test_errors_carry_the_cli_messages(synth_dataset, tmp_path):
    root, specs = synth_dataset
    with pytest.raises(posebench.InputError, match="dataset: expected a folder"):
        posebench.evaluate(str(tmp_path / "absent"), specs)
    with pytest.raises(posebench.InputError, match="methods"):
        posebench.evaluate(root, ["no-equals-sign"])
    with pytest.raises(posebench.InputError, match="duplicate"):
        posebench.evaluate(root, specs, duplicates="best")
    with pytest.raises(posebench.InputError, match="unknown predictor|predictor"):
        posebench.predict(root, "no_such_predictor")
    with pytest.raises(ValueError):
        posebench.Dataset(root).ground_truth("48/1/2")


def test_predictor_options_carry_their_ranges_and_out_of_range_is_an_error(synth_dataset):
    root, specs = synth_dataset
    smoother = next(p for p in posebench.predictors() if p["name"] == "temporal_smoother")
    options = {o["name"]: o for o in smoother["options"]}
    assert options["max_translation_m"]["min"] == 0.0
    assert options["max_translation_m"]["min_exclusive"] is True
    assert options["max_translation_m"]["max"] is None
    assert options["max_rotation_deg"]["max"] == 180.0
    for p in posebench.predictors():
        for o in p["options"]:
            if o["type"] in ("int", "double"):
                assert o["min"] is not None or o["max"] is not None, (p["name"], o["name"])
    path = specs["SimPoseCNN"].split(":", 1)[1]
    with pytest.raises(posebench.InputError, match=r"max_translation_m=-1: expected a number in"):
        posebench.predict(root, "temporal_smoother",
                          {"base": "posecnn", "base.path": path, "max_translation_m": "-1"})


# evaluate(metrics=["bop19"]): the BOP19 record on the synthetic BOP dataset of tests/data/bop19,
# whose AR_MSSD and AR_MSPD are bop_toolkit's (synth_reference.json).
def test_evaluate_bop19():
    import json
    here = os.path.join(os.path.dirname(__file__), "..", "tests", "data", "bop19")
    root = os.path.join(here, "synth")
    with open(os.path.join(here, "synth_reference.json")) as f:
        ref = json.load(f)
    r = posebench.evaluate(root, {"S": "bop:" + os.path.join(root, "est_synth-test.csv")},
                           metrics=["bop19"], bop_image_width=640, allow_missing=True,
                           bootstrap=0, vsd=False)
    bop = r["methods"][0]["bop19"]
    assert bop["average_recall"] is None  # no VSD: no BOP AR
    for name in ("mssd", "mspd"):
        assert bop["metrics"][name]["tp_counts"] == ref["metrics"][name]["tp_counts"]
        assert abs(bop["metrics"][name]["average_recall"] -
                   ref["metrics"][name]["average_recall"]) < 1e-12
    with pytest.raises(posebench.InputError, match="unknown BOP dataset 'synth'"):
        posebench.evaluate(root, {"S": "bop:" + os.path.join(root, "est_synth-test.csv")},
                           metrics=["bop19"], allow_missing=True, bootstrap=0)
    # bop_dataset names the dataset (--bop-dataset): ycbv's width 640.
    named = posebench.evaluate(root, {"S": "bop:" + os.path.join(root, "est_synth-test.csv")},
                               metrics=["bop19"], bop_dataset="ycbv", allow_missing=True,
                               bootstrap=0, vsd=False)["methods"][0]["bop19"]
    assert named["dataset"] == "ycbv" and named["image_width"] == 640
    assert named["metrics"]["mspd"]["tp_counts"] == ref["metrics"]["mspd"]["tp_counts"]
    # VSD (the default) renders meshes: this dataset's models are point clouds.
    with pytest.raises(posebench.InputError, match="expected a mesh with faces"):
        posebench.evaluate(root, {"S": "bop:" + os.path.join(root, "est_synth-test.csv")},
                           metrics=["bop19"], bop_image_width=640, bop_vsd_delta=15,
                           allow_missing=True, bootstrap=0)

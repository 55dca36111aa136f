"""bop_toolkit's BOP19 scores of posebench's errors on `synth --bop-dataset NAME` datasets.

For BOP datasets other than ycbv (tless with its test_primesense split and 720-pixel width, itodd
with VSD delta 5 mm, lmo with its sparse obj_ids): the dataset's parameters come from
bop_toolkit's own dataset_params.py (get_split_params, get_model_params, get_im_size), and the
errors of the posebench results file (`evaluate --metrics bop19`) are scored as
eval_calc_scores.py scores them: normalised by models_info's diameter (mssd) or by 640 / im_width
(mspd), matched by pose_matching.match_poses_scene, counted by score.calc_localization_scores over
dp_split["scene_ids"] and dp_model["obj_ids"], for every correct_th of eval_bop19_pose.py (and
each VSD tau). Writes the tp counts, recalls and ARs to OUT (tests/data/bop19/datasets_reference.json
holds one entry per dataset; tests/bop19_datasets_e2e_test.cc reads it). Regenerate:
  for d in tless itodd lmo; do n=2; [ $d = tless ] || n=1  # tless: 2 scenes, the others 1
    build/tools/posebench-vision synth --out /tmp/s_$d --scenes $n --frames 10 --bop-dataset $d
    build/tools/posebench-vision evaluate --dataset /tmp/s_$d/$d \
        --method SimBOP=bop:/tmp/s_$d/results_bop19/simbop_$d-test.csv --metrics bop19 \
        --allow-missing --bootstrap 0 --out /tmp/s_$d/r.json
  done
  /usr/bin/python3 tests/bop_reference/datasets_scores_reference.py \
      tests/data/bop19/datasets_reference.json /tmp/s_tless/tless /tmp/s_tless/r.json \
      /tmp/s_itodd/itodd /tmp/s_itodd/r.json /tmp/s_lmo/lmo /tmp/s_lmo/r.json
"""

import importlib
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import make_reference  # noqa: E402
from vsd_scores_reference import load_json, organise_targets, scene_ground_truth  # noqa: E402


def load_dataset_params():
    """dataset_params.py of the pinned commit; its `inout` import (used only by
    get_camera_params, not called here) is given the subset make_reference imports."""
    bt = make_reference.load_bop_toolkit(make_reference.DEFAULT_BOP_TOOLKIT_GIT,
                                         make_reference.BOP_TOOLKIT_COMMIT)
    pkg = os.path.dirname(bt["misc"].__file__)
    src = subprocess.check_output(
        ["git", "--git-dir", make_reference.DEFAULT_BOP_TOOLKIT_GIT, "show",
         make_reference.BOP_TOOLKIT_COMMIT + ":bop_toolkit_lib/dataset_params.py"], text=True)
    with open(os.path.join(pkg, "dataset_params.py"), "w") as f:
        f.write(src)
    with open(os.path.join(pkg, "inout.py"), "w") as f:
        f.write("from bop_toolkit_lib.inout_subset import *  # noqa\n")
    bt["dataset_params"] = importlib.import_module("bop_toolkit_lib.dataset_params")
    return bt


def score_dataset(bt, root, results_path):
    dpm, pm, score = bt["dataset_params"], bt["pose_matching"], bt["score"]
    with open(results_path) as f:
        bop = json.load(f)["methods"][0]["bop19"]
    name = os.path.basename(os.path.normpath(root))
    datasets_path = os.path.dirname(os.path.normpath(root))
    dp_split = dpm.get_split_params(datasets_path, name, "test")
    dp_model = dpm.get_model_params(datasets_path, name, "eval")
    im_width = dpm.get_im_size(dp_split, None, None)[0]
    models_info = load_json(os.path.join(root, "models", "models_info.json"))
    with open(os.path.join(root, "test_targets_bop19.json")) as f:
        targets = json.load(f)
    targets_org = organise_targets(targets)
    scenes = {}
    for scene_id in targets_org:
        d = os.path.join(dp_split["split_path"], "{:06d}".format(scene_id))
        scenes[scene_id] = (load_json(os.path.join(d, "scene_gt.json")),
                            load_json(os.path.join(d, "scene_gt_info.json")))
    ths = {"vsd": [float(t) for t in np.arange(0.05, 0.51, 0.05)],
           "mssd": [float(t) for t in np.arange(0.05, 0.51, 0.05)],
           "mspd": [float(t) for t in np.arange(5, 51, 5)]}
    out = {"dataset": name, "split_path": os.path.basename(dp_split["split_path"]),
           "im_width": im_width, "metrics": {}}
    for metric in ["vsd", "mssd", "mspd"]:
        settings = 10 if metric == "vsd" else 1
        recalls, tps = [], []
        for setting in range(settings):
            errors = {}
            for e in bop["estimates"]:
                errs = {}
                for i, g in enumerate(e["gt_ids"]):
                    v = e[metric][i][setting] if metric == "vsd" else e[metric][i]
                    v = float("inf") if v is None else v
                    if metric == "mssd":  # normalized_by_diameter
                        v = v / float(models_info[e["obj_id"]]["diameter"])
                    if metric == "mspd":  # normalized_by_im_width
                        v = (640.0 / im_width) * v
                    errs[g] = [v]
                errors.setdefault(e["scene"], []).append({
                    "im_id": e["frame"], "obj_id": e["obj_id"], "est_id": e["est_id"],
                    "score": e["score"], "scene_id": e["scene"], "errors": errs,
                    "gt_visib_fracts": {g: e["gt_visib_fracts"][i]
                                        for i, g in enumerate(e["gt_ids"])}})
            for th in ths[metric]:
                matches = []
                for scene_id, scene_targets in targets_org.items():
                    gt_curr, info_curr, valid = scene_ground_truth(*scenes[scene_id],
                                                                   scene_targets)
                    scene_errs = json.loads(json.dumps(errors.get(scene_id, [])))
                    for err in scene_errs:
                        err["errors"] = {int(g): v for g, v in err["errors"].items()}
                        err["gt_visib_fracts"] = {int(g): v
                                                  for g, v in err["gt_visib_fracts"].items()}
                    matches += pm.match_poses_scene(scene_id, gt_curr, info_curr, valid,
                                                    scene_errs, [th], -1)
                s = score.calc_localization_scores(dp_split["scene_ids"], dp_model["obj_ids"],
                                                   matches, -1, do_print=False)
                recalls.append(s["recall"])
                tps.append(s["tp_count"])
        out["metrics"][metric] = {"tp_counts": tps, "recalls": recalls,
                                  "targets_count": s["targets_count"],
                                  "average_recall": float(np.mean(recalls))}
        ours = bop["metrics"][metric]
        print(name, metric, "bop_toolkit", out["metrics"][metric]["average_recall"],
              "posebench", ours["average_recall"], "tp equal:", ours["tp_counts"] == tps)
    out["average_recall"] = float(np.mean([out["metrics"][m]["average_recall"]
                                           for m in ["vsd", "mssd", "mspd"]]))
    print(name, "AR bop_toolkit", out["average_recall"], "posebench", bop["average_recall"])
    return out


def main(out_path, *pairs):
    bt = load_dataset_params()
    ref = {}
    for root, results in zip(pairs[0::2], pairs[1::2]):
        entry = score_dataset(bt, root, results)
        ref[entry["dataset"]] = entry
    with open(out_path, "w") as f:
        json.dump(ref, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main(*sys.argv[1:])

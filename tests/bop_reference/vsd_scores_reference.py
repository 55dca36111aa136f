"""bop_toolkit's BOP19 VSD scoring of posebench's VSD errors on a `synth --bop` dataset.

The VSD errors themselves are checked against bop_toolkit's pose_error.vsd elsewhere
(vsd_reference.py); this checks the scoring of the 10 tau settings: eval_bop19_pose.py runs
eval_calc_scores.py once per (tau, correct_th), each over the errors of that tau
(eval_calc_errors.py keeps err["errors"][gt_id][vsd_tau_id]), with pose_matching.match_poses_scene
and score.calc_localization_scores. Reads a posebench results file of
`evaluate --metrics bop19` (its estimates' vsd errors), scores them with bop_toolkit's own
files (imported at run time by make_reference.load_bop_toolkit) and writes the tp counts and
recalls, tau-major, to OUT (tests/data/bop19/synth_vsd_reference.json, read by
tests/bop19_vsd_e2e_test.cc). Regenerate:
  build/tools/posebench synth --out /tmp/s --scenes 2 --frames 10 --bop
  build/tools/posebench evaluate --dataset /tmp/s/bop \
      --method SimBOP=bop:/tmp/s/results_bop19/simbop_ycbv-test.csv --metrics bop19 \
      --bop-image-width 640 --bop-vsd-delta 15 --allow-missing --bootstrap 0 --out /tmp/s/r.json
  /usr/bin/python3 tests/bop_reference/vsd_scores_reference.py /tmp/s/bop /tmp/s/r.json \
      tests/data/bop19/synth_vsd_reference.json
"""

import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import make_reference  # noqa: E402


def load_json(path):
    with open(path) as f:
        content = json.load(f)
    return {int(k) if k.lstrip("-").isdigit() else k: v for k, v in content.items()}


def organise_targets(targets):
    """test_targets_bop19.json's entries as {scene_id: {im_id: {obj_id: target}}}
    (eval_calc_scores.py's targets_org)."""
    targets_org = {}
    for t in targets:
        targets_org.setdefault(t["scene_id"], {}).setdefault(t["im_id"], {})[t["obj_id"]] = t
    return targets_org


def scene_ground_truth(scene_gt, scene_gt_info, scene_targets):
    """eval_calc_scores.py's per-scene inputs of match_poses_scene: the ground truth and its info
    of the target images, and which instances are valid: per image, the instances of each target
    object by decreasing visib_fract, at most the target's inst_count of them."""
    gt_curr, info_curr, valid = {}, {}, {}
    for im_id, im_targets in scene_targets.items():
        im_gt, im_info = scene_gt[im_id], scene_gt_info[im_id]
        gt_curr[im_id], info_curr[im_id] = im_gt, im_info
        valid[im_id] = [True] * len(im_gt)
        order = sorted(range(len(im_gt)), key=lambda g: im_info[g]["visib_fract"], reverse=True)
        to_add = {o: trg["inst_count"] for o, trg in im_targets.items()}
        for g in order:
            o = im_gt[g]["obj_id"]
            if o in to_add and to_add[o] > 0:
                to_add[o] -= 1
            else:
                valid[im_id][g] = False
    return gt_curr, info_curr, valid


def ar_vsd(root, estimates, pm=None, score=None):
    """bop_toolkit's BOP19 VSD recalls of `estimates` (a results file's bop19 "estimates": scene,
    frame, obj_id, est_id, score, gt_ids, gt_visib_fracts, vsd) on the BOP dataset at `root`;
    pm, score: bop_toolkit's pose_matching and score modules (default: imported here)."""
    if pm is None or score is None:
        bt = make_reference.load_bop_toolkit(make_reference.DEFAULT_BOP_TOOLKIT_GIT,
                                             make_reference.BOP_TOOLKIT_COMMIT)
        pm, score = bt["pose_matching"], bt["score"]
    with open(os.path.join(root, "test_targets_bop19.json")) as f:
        targets = json.load(f)
    targets_org = organise_targets(targets)
    obj_ids = sorted({t["obj_id"] for t in targets})
    scenes = {}
    for scene_id in targets_org:
        d = os.path.join(root, "test", "{:06d}".format(scene_id))
        scenes[scene_id] = (load_json(os.path.join(d, "scene_gt.json")),
                            load_json(os.path.join(d, "scene_gt_info.json")))
    # eval_calc_errors.py's errors of all taus, in posebench's order (the CSV's, per target).
    errors = {}
    for e in estimates:
        errors.setdefault(e["scene"], []).append({
            "im_id": e["frame"], "obj_id": e["obj_id"], "est_id": e["est_id"],
            "score": e["score"], "scene_id": e["scene"],
            "errors": {g: [float("inf") if v is None else v for v in e["vsd"][i]]
                       for i, g in enumerate(e["gt_ids"])},
            "gt_visib_fracts": {g: e["gt_visib_fracts"][i] for i, g in enumerate(e["gt_ids"])}})
    taus = [float(t) for t in np.arange(0.05, 0.51, 0.05)]
    correct_th = [float(t) for t in np.arange(0.05, 0.51, 0.05)]
    recalls, tps = [], []
    for tau_id in range(len(taus)):
        for th in correct_th:
            matches = []
            for scene_id, scene_targets in targets_org.items():
                gt_curr, info_curr, valid = scene_ground_truth(*scenes[scene_id], scene_targets)
                scene_errs = json.loads(json.dumps(errors.get(scene_id, [])))
                for err in scene_errs:  # the files of tau vsd_tau_id (eval_calc_errors.py)
                    err["errors"] = {int(g): [v[tau_id]] for g, v in err["errors"].items()}
                    err["gt_visib_fracts"] = {int(g): v for g, v in err["gt_visib_fracts"].items()}
                matches += pm.match_poses_scene(scene_id, gt_curr, info_curr, valid, scene_errs,
                                                [th], -1)
            s = score.calc_localization_scores(sorted(targets_org), obj_ids, matches, -1,
                                               do_print=False)
            recalls.append(s["recall"])
            tps.append(s["tp_count"])
    return {"taus": taus, "thresholds": correct_th, "tp_counts": tps, "recalls": recalls,
            "targets_count": s["targets_count"], "average_recall": float(np.mean(recalls))}


def main(root, results_path, out_path):
    with open(results_path) as f:
        bop = json.load(f)["methods"][0]["bop19"]
    ref = ar_vsd(root, bop["estimates"])
    tps = ref["tp_counts"]
    with open(out_path, "w") as f:
        json.dump(ref, f, indent=1)
        f.write("\n")
    ours = bop["metrics"]["vsd"]
    print("bop_toolkit AR_VSD", ref["average_recall"], "posebench", ours["average_recall"])
    print("tp counts equal:", ours["tp_counts"] == tps)


if __name__ == "__main__":
    main(*sys.argv[1:4])

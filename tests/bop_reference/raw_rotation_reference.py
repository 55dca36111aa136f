#!/usr/bin/python3
"""bop_toolkit's BOP19 errors and scores of rotation matrices that are no rotation.

bop_toolkit reads R of a BOP19 CSV as nine floats (inout.load_bop_results) and passes it, as
given, to pose_error.mssd / mspd / vsd (scripts/eval_calc_errors.py): nothing checks that it is
orthonormal or that det(R) = +1. This writes a CSV on the small synthetic BOP dataset of
synth_reference.py (tests/data/bop19/synth/) whose rows, derived from the ground truth, hold such
matrices, and runs bop_toolkit's evaluation of synth_reference.score_dataset on it:

  kind 0  R_g x 1.002            uniformly scaled (R^T R = 1.004 I): within every threshold
  kind 1  R_g diag(1, 1, -1)     a reflection (det -1)
  kind 2  -R_g                   a point reflection (det -1)
  kind 3  R_g [[1 .02 0] [0 1 0] [0 0 1]]  a shear
  kind 4  R_g with one NaN entry (bop_toolkit: NaN errors, never matched)
  kind 5  R_g turned by 3 degrees: a valid rotation (the control)

Each row is shifted by a few mm. Outputs tests/data/bop19/synth/est_rawrot_synth-test.csv and
tests/data/bop19/raw_rotation_reference.json (read by eval/bop19_test.cc). Run with Debian's
/usr/bin/python3 (python3-numpy, python3-scipy); bop_toolkit's files are imported as
make_reference.py does (--bop-toolkit-git, default $BOP_TOOLKIT_GIT or the workspace snapshot).
"""

import argparse
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import make_reference  # noqa: E402
import synth_reference  # noqa: E402

KINDS = ["scaled", "reflected", "point-reflected", "sheared", "nan", "rotation"]


def variant(kind, r_g):
    if kind == 0:
        return 1.002 * r_g
    if kind == 1:
        return r_g @ np.diag([1.0, 1.0, -1.0])
    if kind == 2:
        return -r_g
    if kind == 3:
        return r_g @ np.array([[1.0, 0.02, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    if kind == 4:
        r = r_g.copy()
        r[1, 2] = float("nan")
        return r
    return synth_reference.rotation([0.3, -0.5, 0.8], 3.0) @ r_g


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bop-toolkit-git", default=make_reference.DEFAULT_BOP_TOOLKIT_GIT)
    ap.add_argument("--bop-toolkit-commit", default=make_reference.BOP_TOOLKIT_COMMIT)
    args = ap.parse_args()
    bt = make_reference.load_bop_toolkit(args.bop_toolkit_git, args.bop_toolkit_commit)
    root = os.path.join(make_reference.OUT, "synth")
    with open(os.path.join(root, "test_targets_bop19.json")) as f:
        targets = json.load(f)
    lines = ["scene_id,im_id,obj_id,score,R,t,time"]
    kinds = []
    gts = {}
    n = 0
    for target in targets:
        scene, im, obj = target["scene_id"], target["im_id"], target["obj_id"]
        if scene not in gts:
            with open(os.path.join(root, "test", "{:06d}".format(scene), "scene_gt.json")) as f:
                gts[scene] = json.load(f)
        for gt in gts[scene][str(im)]:
            if gt["obj_id"] != obj:
                continue
            kind = n % len(KINDS)
            r = variant(kind, np.array(gt["cam_R_m2c"], float).reshape(3, 3))
            t = np.array(gt["cam_t_m2c"], float) + np.array([2.0, -1.5, 3.0]) * ((n % 3) + 1)
            lines.append("{},{},{},{!r},{},{},0.25".format(
                scene, im, obj, 1.0 - 0.001 * n, " ".join(repr(float(x)) for x in r.ravel()),
                " ".join(repr(float(x)) for x in t)))
            kinds.append({"scene_id": scene, "im_id": im, "obj_id": obj, "kind": KINDS[kind],
                          "det": float(np.linalg.det(r)) if kind != 4 else None})
            n += 1
    csv_path = os.path.join(root, "est_rawrot_synth-test.csv")
    with open(csv_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    result = synth_reference.score_dataset(bt, root, csv_path, synth_reference.OBJECTS, 640)
    result["rows_kinds"] = kinds
    with open(os.path.join(make_reference.OUT, "raw_rotation_reference.json"), "w") as f:
        json.dump(result, f, indent=0)
    print("raw_rotation_reference.json: {} rows, AR_MSSD {:.6f}, AR_MSPD {:.6f}".format(
        result["rows"], result["metrics"]["mssd"]["average_recall"],
        result["metrics"]["mspd"]["average_recall"]))


if __name__ == "__main__":
    main()

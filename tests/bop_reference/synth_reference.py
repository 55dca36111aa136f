"""A small BOP dataset in the ycbv layout and bop_toolkit's BOP19 scores on it.

Called by make_reference.py (which imports bop_toolkit's files). Writes
tests/data/bop19/synth/ (the dataset and est_synth-test.csv) and
tests/data/bop19/synth_reference.json.

The dataset exercises what the matching and the counting depend on: several instances of one
object in an image, inst_count below the instance count (only the most visible are valid,
ties in visib_fract), estimates near, far, behind a symmetry and of objects not in the image,
equal scores, more estimates than inst_count, a target image with no estimate (its targets are
misses), an image and rows outside the targets, and MSSD's sphere test.
"""

import copy
import json
import math
import os

import numpy as np

OBJECTS = [1, 2, 16, 18]  # continuous, none, discrete, discrete + continuous (models_info_test)
K = [1066.778, 0.0, 312.9869, 0.0, 1067.487, 241.3109, 0.0, 0.0, 1.0]


def rotation(axis, angle_deg):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    a = math.radians(angle_deg)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * k @ k


def write_ply(path, pts):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n".format(len(pts)))
        for p in pts:
            f.write("{} {} {}\n".format(*[repr(float(x)) for x in p]))


def make_dataset(bt, data, out):
    import make_reference as mr
    rng = np.random.default_rng(2019)
    classes = mr.read_classes(data)
    with open(os.path.join(out, "models_info_test.json")) as f:
        info_all = json.load(f)
    root = os.path.join(out, "synth")
    os.makedirs(os.path.join(root, "models_eval"), exist_ok=True)
    models_info = {}
    for obj_id in OBJECTS:
        pts = mr.load_points_mm(data, classes[obj_id - 1])[::10]
        pts = np.round(pts * 16.0) / 16.0  # exact in float32 (PLY float) and in double
        write_ply(os.path.join(root, "models_eval", "obj_{:06d}.ply".format(obj_id)), pts)
        info = {k: v for k, v in info_all[str(obj_id)].items() if k != "diameter"}
        info["diameter"] = float(bt["misc"].calc_pts_diameter(pts))
        models_info[str(obj_id)] = info
    with open(os.path.join(root, "models_eval", "models_info.json"), "w") as f:
        json.dump(models_info, f, indent=1)

    syms = {o: bt["misc"].get_symmetry_transformations(
        {k: v for k, v in models_info[str(o)].items()}, 0.01) for o in OBJECTS}
    targets, rows = [], []
    for scene_id in [48, 49]:
        scene_gt, scene_gt_info, scene_camera = {}, {}, {}
        for im_id in range(1, 11):
            n = int(rng.integers(3, 6))
            objs = [int(rng.choice(OBJECTS)) for _ in range(n)]
            if im_id % 3 == 1:
                objs[1] = objs[0]  # two instances of one object
            gts, infos = [], []
            for o in objs:
                r = rotation(rng.normal(size=3), rng.uniform(0, 180))
                t = [float(rng.uniform(-150, 150)), float(rng.uniform(-100, 100)),
                     float(rng.uniform(600, 1200))]
                gts.append({"cam_R_m2c": [float(x) for x in r.ravel()], "cam_t_m2c": t,
                            "obj_id": o})
                infos.append({"visib_fract": float(rng.choice([0.0, 0.25, 0.5, 0.5, 0.8, 1.0]))})
            scene_gt[str(im_id)] = gts
            scene_gt_info[str(im_id)] = infos
            scene_camera[str(im_id)] = {"cam_K": K, "depth_scale": 0.1}
            in_targets = not (scene_id == 49 and im_id == 10)
            counts = {}
            for o in objs:
                counts[o] = counts.get(o, 0) + 1
            if in_targets:
                for o in sorted(counts):
                    inst = int(rng.integers(1, counts[o] + 1))
                    targets.append({"im_id": im_id, "inst_count": inst, "obj_id": o,
                                    "scene_id": scene_id})
            if scene_id == 48 and im_id == 5:
                continue  # a target image absent from the CSV
            time_s = float(rng.uniform(0.1, 2.0))
            for o in sorted(counts) + [int(rng.choice(OBJECTS))]:
                inst = [g for g in gts if g["obj_id"] == o]
                for _ in range(int(rng.integers(0, counts.get(o, 1) + 2))):
                    if inst:
                        g = inst[int(rng.integers(len(inst)))]
                        r_g = np.array(g["cam_R_m2c"]).reshape(3, 3)
                        t_g = np.array(g["cam_t_m2c"])
                    else:
                        r_g, t_g = np.eye(3), np.array([0.0, 0.0, 900.0])
                    kind = rng.integers(4)
                    deg, mm = [(3.0, 5.0), (15.0, 20.0), (90.0, 150.0), (5.0, 10.0)][kind]
                    r_e = rotation(rng.normal(size=3), rng.uniform(0, deg)) @ r_g
                    if kind == 3:  # near a symmetric copy
                        s = syms[o][int(rng.integers(len(syms[o])))]
                        t_e = t_g + r_e @ s["t"].ravel()
                        r_e = r_e @ s["R"]
                    else:
                        t_e = t_g.copy()
                    t_e = t_e + rng.uniform(-mm, mm, size=3)
                    score = float(rng.choice([0.5, 0.9, float(rng.uniform(0, 1))]))
                    rows.append((scene_id, im_id, o, score, r_e, t_e, time_s))
        scene_dir = os.path.join(root, "test", "{:06d}".format(scene_id))
        os.makedirs(scene_dir, exist_ok=True)
        for name, obj in [("scene_gt", scene_gt), ("scene_gt_info", scene_gt_info),
                          ("scene_camera", scene_camera)]:
            with open(os.path.join(scene_dir, name + ".json"), "w") as f:
                json.dump(obj, f, indent=1)
    with open(os.path.join(root, "test_targets_bop19.json"), "w") as f:
        json.dump(targets, f, indent=1)
    csv_path = os.path.join(root, "est_synth-test.csv")
    rng.shuffle(rows)
    with open(csv_path, "w") as f:
        f.write("scene_id,im_id,obj_id,score,R,t,time\n")
        for s, i, o, score, r, t, time_s in rows:
            f.write("{},{},{},{},{},{},{}\n".format(
                s, i, o, repr(score), " ".join(repr(float(x)) for x in r.ravel()),
                " ".join(repr(float(x)) for x in t), repr(time_s)))
    return root, csv_path


def run(bt, data, out):
    root, csv_path = make_dataset(bt, data, out)
    result = score_dataset(bt, root, csv_path, OBJECTS, 640)
    with open(os.path.join(out, "synth_reference.json"), "w") as f:
        json.dump(result, f, indent=0)
    print("synth_reference.json: {} rows, {} evaluated, AR_MSSD {:.6f}, AR_MSPD {:.6f}".format(
        result["rows"], len(result["estimates"]), result["metrics"]["mssd"]["average_recall"],
        result["metrics"]["mspd"]["average_recall"]))


def score_dataset(bt, root, csv_path, obj_ids, im_width):
    """bop_toolkit's BOP19 MSSD/MSPD evaluation of csv_path on the BOP dataset at root."""
    misc, pe = bt["misc"], bt["pose_error"]
    pm, score, io = bt["pose_matching"], bt["score"], bt["inout_subset"]
    OBJECTS = obj_ids  # noqa: N806 (the objects of the dataset)

    def load_json(path, keys_to_int=False):
        with open(path) as f:
            content = json.load(f)
        if keys_to_int:  # inout.load_json(keys_to_int=True)
            content = {int(k) if k.lstrip("-").isdigit() else k: v for k, v in content.items()}
        return content

    models_info = load_json(os.path.join(root, "models_eval", "models_info.json"), True)
    models = {o: io.load_ply(os.path.join(root, "models_eval", "obj_{:06d}.ply".format(o)))
              for o in OBJECTS}
    models_sym = {o: misc.get_symmetry_transformations(models_info[o], 0.01) for o in OBJECTS}
    targets = load_json(os.path.join(root, "test_targets_bop19.json"))
    targets_org = {}
    for target in targets:  # eval_calc_errors.py, "Organize the targets"
        targets_org.setdefault(target["scene_id"], {}).setdefault(
            target["im_id"], {})[target["obj_id"]] = target
    ests = io.load_bop_results(csv_path)
    ests_org = {}
    for est in ests:
        ests_org.setdefault(est["scene_id"], {}).setdefault(est["im_id"], {}).setdefault(
            est["obj_id"], []).append(est)

    scenes = {}
    for scene_id in targets_org:
        d = os.path.join(root, "test", "{:06d}".format(scene_id))
        scene_gt = load_json(os.path.join(d, "scene_gt.json"), True)
        for im_id in scene_gt:  # inout.load_scene_gt
            for gt in scene_gt[im_id]:
                gt["cam_R_m2c"] = np.array(gt["cam_R_m2c"], np.float64).reshape((3, 3))
                gt["cam_t_m2c"] = np.array(gt["cam_t_m2c"], np.float64).reshape((3, 1))
        scene_camera = load_json(os.path.join(d, "scene_camera.json"), True)
        for im_id in scene_camera:  # inout.load_scene_camera
            scene_camera[im_id]["cam_K"] = np.array(scene_camera[im_id]["cam_K"],
                                                    np.float64).reshape((3, 3))
        scenes[scene_id] = (scene_gt, load_json(os.path.join(d, "scene_gt_info.json"), True),
                            scene_camera)

    # scripts/eval_calc_errors.py (n_top = -1), per error type; the errors files' round trip.
    errors = {}
    for error_type in ["mssd", "mspd"]:
        errors[error_type] = {}
        for scene_id, scene_targets in targets_org.items():
            scene_gt, scene_gt_info, scene_camera = scenes[scene_id]
            scene_errs = []
            for im_id, im_targets in scene_targets.items():
                K = scene_camera[im_id]["cam_K"]
                for obj_id, target in im_targets.items():
                    n_top_curr = target["inst_count"]
                    try:
                        obj_ests = ests_org[scene_id][im_id][obj_id]
                    except KeyError:
                        obj_ests = []
                    obj_ests_sorted = sorted(enumerate(obj_ests), key=lambda x: x[1]["score"],
                                             reverse=True)[slice(0, n_top_curr)]
                    for est_id, est in obj_ests_sorted:
                        R_e, t_e = est["R"], est["t"]
                        errs, gt_visib_fracts = {}, {}
                        for gt_id, gt in enumerate(scene_gt[im_id]):
                            if gt["obj_id"] != obj_id:
                                continue
                            R_g, t_g = gt["cam_R_m2c"], gt["cam_t_m2c"]
                            if error_type == "mssd":
                                center_dist = np.linalg.norm(t_e - t_g)
                                if not center_dist < models_info[obj_id]["diameter"]:
                                    e = [float("inf")]
                                else:
                                    e = [pe.mssd(R_e, t_e, R_g, t_g, models[obj_id]["pts"],
                                                 models_sym[obj_id])]
                            else:
                                e = [pe.mspd(R_e, t_e, R_g, t_g, K, models[obj_id]["pts"],
                                             models_sym[obj_id])]
                            errs[gt_id] = e
                            gt_visib_fracts[gt_id] = scene_gt_info[im_id][gt_id]["visib_fract"]
                        scene_errs.append({"im_id": im_id, "obj_id": obj_id, "est_id": est_id,
                                           "score": est["score"], "errors": errs,
                                           "scene_id": scene_id,
                                           "gt_visib_fracts": gt_visib_fracts})
            # inout.save_json / load_json(keys_to_int=True) of errors_{scene}.json
            loaded = json.loads(json.dumps(scene_errs))
            for e in loaded:
                e["errors"] = {int(k): v for k, v in e["errors"].items()}
                e["gt_visib_fracts"] = {int(k): v for k, v in e["gt_visib_fracts"].items()}
            errors[error_type][scene_id] = loaded

    # scripts/eval_calc_scores.py (visib_gt_min = -1, localization) per threshold.
    correct_th = {"mssd": [float(th) for th in np.arange(0.05, 0.51, 0.05)],
                  "mspd": [float(th) for th in np.arange(5, 51, 5)]}
    result = {"metrics": {}}
    for error_type in ["mssd", "mspd"]:
        recalls, tps, obj_recalls = [], [], []
        for th in correct_th[error_type]:
            matches = []
            for scene_id, scene_targets in targets_org.items():
                scene_gt, scene_gt_info, _ = scenes[scene_id]
                scene_gt_curr, scene_gt_curr_info, scene_gt_valid = {}, {}, {}
                for im_id, im_targets in scene_targets.items():
                    scene_gt_curr[im_id] = scene_gt[im_id]
                    scene_gt_curr_info[im_id] = scene_gt_info[im_id]
                    im_gt, im_gt_info = scene_gt[im_id], scene_gt_info[im_id]
                    scene_gt_valid[im_id] = [True] * len(im_gt)
                    gt_ids_sorted = sorted(range(len(im_gt)),
                                           key=lambda gt_id: im_gt_info[gt_id]["visib_fract"],
                                           reverse=True)
                    to_add = {obj_id: trg["inst_count"] for obj_id, trg in im_targets.items()}
                    for gt_id in gt_ids_sorted:
                        obj_id = im_gt[gt_id]["obj_id"]
                        if obj_id in to_add.keys() and to_add[obj_id] > 0:
                            scene_gt_valid[im_id][gt_id] = True
                            to_add[obj_id] -= 1
                        else:
                            scene_gt_valid[im_id][gt_id] = False
                scene_errs = copy.deepcopy(errors[error_type][scene_id])
                if error_type == "mssd":
                    for err in scene_errs:
                        diameter = float(models_info[err["obj_id"]]["diameter"])
                        for gt_id in err["errors"].keys():
                            err["errors"][gt_id] = [e / diameter for e in err["errors"][gt_id]]
                else:
                    for err in scene_errs:
                        factor = 640.0 / im_width  # dataset_params im_size[0]
                        for gt_id in err["errors"].keys():
                            err["errors"][gt_id] = [factor * e for e in err["errors"][gt_id]]
                matches += pm.match_poses_scene(scene_id, scene_gt_curr, scene_gt_curr_info,
                                                scene_gt_valid, scene_errs, [th], -1)
            scores = score.calc_localization_scores(sorted(targets_org), OBJECTS, matches, -1,
                                                    do_print=False)
            recalls.append(scores["recall"])
            tps.append(scores["tp_count"])
            obj_recalls.append({str(k): v for k, v in scores["obj_recalls"].items()})
        result["metrics"][error_type] = {
            "thresholds": correct_th[error_type], "recalls": recalls, "tp_counts": tps,
            "targets_count": scores["targets_count"], "average_recall": float(np.mean(recalls)),
            "obj_recalls": obj_recalls}

    check_passed, check_msg, times, times_available = io.check_consistent_timings(ests, "im_id")
    assert check_passed, check_msg
    result["average_time_per_image"] = float(np.mean(list(times.values()))) \
        if times_available else -1.0
    result["estimates"] = []
    for error_type in ["mssd", "mspd"]:
        for scene_id in sorted(errors[error_type]):
            for i, e in enumerate(errors[error_type][scene_id]):
                if error_type == "mssd":
                    result["estimates"].append({
                        "scene_id": scene_id, "im_id": e["im_id"], "obj_id": e["obj_id"],
                        "est_id": e["est_id"], "score": e["score"], "mssd": {}, "mspd": {}})
                entry = [x for x in result["estimates"] if x["scene_id"] == scene_id][i]
                entry[error_type] = {str(k): (v[0] if math.isfinite(v[0]) else
                                              "nan" if math.isnan(v[0]) else "inf")
                                     for k, v in e["errors"].items()}
    result["rows"] = len(ests)
    return result

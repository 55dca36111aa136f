#!/usr/bin/python3
"""A ycbv-sized BOP dataset for timing `posebench evaluate --metrics bop19` with VSD.

There is no ycbv BOP ground truth or depth in ../shared/data, so this builds one, for timing
only (docs/performance.md, "A whole ycbv-sized BOP19 evaluation"): the 900 images of the real
BOP19 CSV (../shared/data/ycbv/bop/*.csv, 4914 rows), 640x480, the ycbv camera K; one
ground-truth instance per (image, object) of the CSV, its first row's pose perturbed by up to
10 degrees and 20 mm (3942 instances, all of them targets); the 21 real YCB-Video meshes
(models/<name>/textured.obj, 16384 triangles each) as models/obj_0000OO.ply in mm (ASCII PLY) with
tests/data/bop19/models_info_test.json (diameters of the real points, test symmetries); each
image's depth the ground-truth instances rendered by posebench.render_depth (nearest wins) in
front of a wall at 1.6 m, as a 16-bit PNG in 0.1 mm (depth_scale 0.1), and scene_gt_info.json
as scripts/calc_gt_info.py computes it (visibility "bop19", delta 15 mm). The CSV is copied
beside it. Nothing of it is stored in the repository.

Needs Debian's python3-numpy, python3-pil and the posebench module (BUILD/python). Usage:
  /usr/bin/python3 bench/make_ycbv_sized_bop.py --out /tmp/ycbv_sized [--build build]
then (docs/performance.md):
  build/tools/posebench evaluate --dataset /tmp/ycbv_sized/bop \
      --method M=bop:/tmp/ycbv_sized/ycbv.csv --metrics bop19 --bop-image-width 640 \
      --bop-vsd-delta 15 --bootstrap 0 --threads 2 --out /tmp/ycbv_sized/r.json
"""

import argparse
import csv
import json
import math
import os
import shutil
import sys

import numpy as np
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CSV_NAME = "cnos-fastsammegapose_ycbv-test_8fe0af14-16e3-431a-83e7-df00e93828a6.csv"
K = np.array([[1066.778, 0.0, 312.9869], [0.0, 1067.487, 241.3109], [0.0, 0.0, 1.0]])
W, H = 640, 480
WALL_MM = 1600.0


def read_obj(path):
    v, f = [], []
    with open(path) as fh:
        for line in fh:
            if line.startswith("v "):
                v.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                idx = [int(t.split("/")[0]) - 1 for t in line.split()[1:]]
                for i in range(1, len(idx) - 1):  # a fan for polygons
                    f.append([idx[0], idx[i], idx[i + 1]])
    return np.array(v) * 1000.0, np.array(f, dtype=np.int64)


def write_ply(path, v, f):
    # ASCII, as synth --bop writes its models (Debian's assimp 5.2.5 aborts in its triangulation
    # step on this file written as binary_little_endian).
    with open(path, "w") as fh:
        fh.write(f"ply\nformat ascii 1.0\nelement vertex {len(v)}\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n")
        fh.writelines(f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in v)
        fh.writelines(f"3 {a} {b} {c}\n" for a, b, c in f)


def rotation(axis, angle):
    axis = axis / np.linalg.norm(axis)
    x = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * x + (1 - math.cos(angle)) * x @ x


def dist_im(depth):
    xs, ys = np.meshgrid(np.arange(W), np.arange(H))
    px = (xs - K[0, 2]) / K[0, 0]
    py = (ys - K[1, 2]) / K[1, 1]
    d = depth.astype(np.float64)
    return np.sqrt((px * d) ** 2 + (py * d) ** 2 + d ** 2)


def bbox(mask):
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        return [-1, -1, -1, -1]
    return [int(xs.min()), int(ys.min()), int(xs.max() - xs.min()), int(ys.max() - ys.min())]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    sys.path.insert(0, os.path.join(args.build, "python"))
    import posebench

    rng = np.random.default_rng(args.seed)
    bop = os.path.join(args.out, "bop")
    os.makedirs(os.path.join(bop, "models"), exist_ok=True)
    with open(os.path.join(args.data, "ycbv", "image_sets", "classes.txt")) as f:
        names = [n.strip() for n in f if n.strip()]
    meshes = {}
    for obj_id, name in enumerate(names, start=1):
        v, f = read_obj(os.path.join(args.data, "ycbv", "models", name, "textured.obj"))
        write_ply(os.path.join(bop, "models", f"obj_{obj_id:06d}.ply"), v, f)
        meshes[obj_id] = (v, f)
    shutil.copy(os.path.join(ROOT, "tests", "data", "bop19", "models_info_test.json"),
                os.path.join(bop, "models", "models_info.json"))
    csv_path = os.path.join(args.data, "ycbv", "bop", CSV_NAME)
    shutil.copy(csv_path, os.path.join(args.out, "ycbv.csv"))
    images = {}
    with open(csv_path) as f:
        for r in csv.DictReader(f):
            im = images.setdefault((int(r["scene_id"]), int(r["im_id"])), {})
            obj = int(r["obj_id"])
            if obj not in im:
                R = np.array([float(x) for x in r["R"].split()]).reshape(3, 3)
                t = np.array([float(x) for x in r["t"].split()])
                im[obj] = (R, t)
    targets, scenes = [], {}
    for (scene, im_id), objs in sorted(images.items()):
        sc = scenes.setdefault(scene, ({}, {}, {}))
        gts, depths = [], []
        for obj, (R, t) in sorted(objs.items()):
            axis = rng.normal(size=3)
            R_g = rotation(axis, math.radians(rng.uniform(0, 10))) @ R
            shift = rng.normal(size=3)
            t_g = t + shift / np.linalg.norm(shift) * rng.uniform(0, 20)
            v, fc = meshes[obj]
            depths.append(posebench.render_depth(v, fc, R_g, t_g, K, W, H))
            gts.append({"cam_R_m2c": [float(x) for x in R_g.ravel()],
                        "cam_t_m2c": [float(x) for x in t_g], "obj_id": obj})
            targets.append({"im_id": im_id, "inst_count": 1, "obj_id": obj, "scene_id": scene})
        scene_depth = np.full((H, W), WALL_MM, dtype=np.float32)
        for d in depths:
            scene_depth = np.where((d > 0) & (d < scene_depth), d, scene_depth)
        png = np.round(scene_depth / 0.1).astype(np.uint16)
        d_dir = os.path.join(bop, "test", f"{scene:06d}", "depth")
        os.makedirs(d_dir, exist_ok=True)
        Image.fromarray(png).save(os.path.join(d_dir, f"{im_id:06d}.png"))
        dist_test = dist_im(png.astype(np.float32) * 0.1)
        infos = []
        for d in depths:
            dist_gt = dist_im(d)
            obj_mask = dist_gt > 0
            visib = obj_mask & ((dist_gt.astype(np.float32) - dist_test.astype(np.float32) <= 15)
                                | (dist_test == 0))
            n_all, n_visib = int(obj_mask.sum()), int(visib.sum())
            infos.append({"bbox_obj": bbox(obj_mask) if n_visib else [-1, -1, -1, -1],
                          "bbox_visib": bbox(visib), "px_count_all": n_all,
                          "px_count_valid": int((obj_mask & (dist_test > 0)).sum()),
                          "px_count_visib": n_visib,
                          "visib_fract": n_visib / n_all if n_all else 0.0})
        sc[0][str(im_id)] = gts
        sc[1][str(im_id)] = {"cam_K": [float(x) for x in K.ravel()], "depth_scale": 0.1}
        sc[2][str(im_id)] = infos
    for scene, (gt, cam, info) in scenes.items():
        d = os.path.join(bop, "test", f"{scene:06d}")
        for name, content in (("scene_gt", gt), ("scene_camera", cam), ("scene_gt_info", info)):
            with open(os.path.join(d, name + ".json"), "w") as f:
                json.dump(content, f)
    with open(os.path.join(bop, "test_targets_bop19.json"), "w") as f:
        json.dump(targets, f)
    print(f"{len(images)} images, {len(targets)} ground-truth instances and targets, "
          f"{len(scenes)} scenes; wrote {bop} and {os.path.join(args.out, 'ycbv.csv')}")


if __name__ == "__main__":
    main()

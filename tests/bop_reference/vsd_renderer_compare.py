#!/usr/bin/python3
"""posebench's VSD against bop_toolkit's VSD with its own OpenGL renderer, renderer_vispy.

Not run by CI (it needs OpenGL). On a `posebench synth --bop` dataset and posebench's
`evaluate --metrics bop19` results file of its SimBOP CSV, for every (estimate, ground truth)
pair that eval_calc_errors.py renders (the bounding-sphere projections overlap), in one process:
- bop_toolkit's path: pose_error.vsd with renderer.create_renderer(w, h, "vispy", mode="depth")
  (eval_calc_errors.py's default renderer_type; the models added with ren.add_object as the
  script adds them), timed whole (its two renders and the formula);
- posebench's path, like for like: posebench.vsd_poses with a posebench.Renderer (the same
  arguments as pose_error.vsd; the models added with add_object(obj_id, path) as the script adds
  them; DepthRenderer and VsdErrors, the code `evaluate --metrics bop19` runs, both renders in
  C++ and a ground-truth render of the call before reused), timed whole; also, timed apart, the
  earlier array path (posebench.render_depth at both poses, every face drawn, and posebench.vsd);
- the timing: each path over a block of --block pairs (32), then the next path over the same
  block, so that a path's calls follow each other as in its own evaluation (posebench's calls
  are slower right after llvmpipe's renders) while the paths still alternate every block, in the
  same phase of the machine; --block 1: each pair's bop_toolkit call, then its
  posebench call (the timing before 2026-12-24 15:30 UTC);
- the depth images compared pixel by pixel (posebench's from Renderer.render_object of a second
  Renderer, outside the timing) (silhouettes: pixels covered by one renderer only;
  depth where both cover a pixel), the VSD errors of both, and AR_VSD scored by bop_toolkit's
  own matching and recall (vsd_scores_reference.ar_vsd) from each renderer's errors.
bop_toolkit (https://github.com/thodan/bop_toolkit, MIT licence, Copyright (c) 2019 Tomas Hodan)
has its Python files written unchanged from its git directory at make_reference's commit into a
temporary folder.

Needs Debian's python3-numpy, python3-scipy, python3-vispy, python3-opengl, python3-imageio,
python3-png (inout.py's imageio.v2 is aliased to Debian's imageio 2.4.1), libegl1, libegl-mesa0, libgl1-mesa-dri, and the posebench module built in
BUILD/python. Headless, Mesa's EGL needs EGL_PLATFORM=surfaceless (set here unless given); the
renderer is then llvmpipe, Mesa's OpenGL on the CPU (printed). Usage:
  build/tools/posebench synth --out /tmp/s --scenes 12 --frames 30 --bop
  build/tools/posebench evaluate --dataset /tmp/s/bop \
      --method SimBOP=bop:/tmp/s/results_bop19/simbop_ycbv-test.csv --metrics bop19 \
      --bop-image-width 640 --bop-vsd-delta 15 --allow-missing --bootstrap 0 --threads 1 \
      --out /tmp/s/r.json
  /usr/bin/python3 tests/bop_reference/vsd_renderer_compare.py /tmp/s/bop \
      /tmp/s/results_bop19/simbop_ycbv-test.csv /tmp/s/r.json [--build build] [--out OUT.json] \
      [--block N] [--evaluate-runs N]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("EGL_PLATFORM", "surfaceless")
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import make_reference  # noqa: E402
import vsd_scores_reference  # noqa: E402


class Recorder:
    """Forwards render_object to bop_toolkit's renderer and keeps the depth images it returns."""

    def __init__(self, ren):
        self.ren, self.depths = ren, []

    def render_object(self, obj_id, R, t, fx, fy, cx, cy):
        out = self.ren.render_object(obj_id, R, t, fx, fy, cx, cy)
        self.depths.append(out["depth"])
        return out


def edge_mask(sil):
    """Pixels of a silhouette with a 4-neighbour outside it (the image border counts as outside)."""
    p = np.pad(sil, 1, constant_values=False)
    inner = p[:-2, 1:-1] & p[2:, 1:-1] & p[1:-1, :-2] & p[1:-1, 2:]
    return sil & ~inner


def compare_depth(d_pb, d_gl, stats):
    s_pb, s_gl = d_pb > 0, d_gl > 0
    diff = s_pb ^ s_gl
    # A differing pixel is "on the silhouette edge" when it is an edge pixel of the silhouette
    # that covers it.
    on_edge = diff & (edge_mask(s_pb) | edge_mask(s_gl))
    both = s_pb & s_gl
    stats["union"] += int((s_pb | s_gl).sum())
    stats["differing"] += int(diff.sum())
    stats["differing_on_edge"] += int(on_edge.sum())
    stats["only_posebench"] += int((s_pb & ~s_gl).sum())
    stats["only_opengl"] += int((s_gl & ~s_pb).sum())
    stats["edge_pixels"] += int((edge_mask(s_pb) | edge_mask(s_gl)).sum())
    if both.any():
        dd = np.abs(d_pb[both].astype(np.float64) - d_gl[both].astype(np.float64))
        stats["max_abs_depth_diff_mm"] = max(stats["max_abs_depth_diff_mm"], float(dd.max()))
        stats["depth_diffs"].append(dd)
        stats["inside_over_1mm"] += int((dd > 1.0).sum())
        stats["inside_pixels"] += int(both.sum())
        rel = dd / d_gl[both]
        stats["max_rel_depth_diff"] = max(stats["max_rel_depth_diff"], float(rel.max()))
    return int(diff.sum())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("root")
    ap.add_argument("csv")
    ap.add_argument("results")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--bop-git", default=make_reference.DEFAULT_BOP_TOOLKIT_GIT)
    ap.add_argument("--out", default=None, help="write the summary JSON here")
    ap.add_argument("--block", type=int, default=32,
                    help="time each path over this many pairs at a time (see below); 1: each "
                         "pair's bop_toolkit call, then its posebench call")
    ap.add_argument("--evaluate-runs", type=int, default=5,
                    help="also time BUILD/tools/posebench evaluate --metrics bop19 --threads 1 "
                         "on ROOT and CSV this many times with VSD and without "
                         "(--bop-without-vsd); 0: not")
    args = ap.parse_args()

    tmp = tempfile.mkdtemp(prefix="bop_toolkit_vispy_")
    # The package's Python files (the snapshot may lack large test data, so no `git archive`).
    names = subprocess.run(["git", "--git-dir", args.bop_git, "ls-tree", "-r", "--name-only",
                            make_reference.BOP_TOOLKIT_COMMIT, "bop_toolkit_lib"],
                           check=True, capture_output=True, text=True).stdout.split()
    for name in [n for n in names if n.endswith(".py") and "/tests/" not in n]:
        os.makedirs(os.path.join(tmp, os.path.dirname(name)), exist_ok=True)
        with open(os.path.join(tmp, name), "wb") as f:
            f.write(subprocess.run(["git", "--git-dir", args.bop_git, "show",
                                    make_reference.BOP_TOOLKIT_COMMIT + ":" + name],
                                   check=True, capture_output=True).stdout)
    sys.path.insert(0, tmp)
    sys.path.insert(0, os.path.join(args.build, "python"))
    # inout.py imports imageio.v2, the name imageio >= 2.16 gives its version-2 API; Debian 12
    # has imageio 2.4.1, whose top-level functions are that API: alias it.
    import imageio
    if not hasattr(imageio, "v2"):
        sys.modules["imageio.v2"] = imageio
    from bop_toolkit_lib import inout, misc, pose_error, pose_matching, score
    from bop_toolkit_lib.rendering import renderer
    import OpenGL.GL as gl
    import posebench

    with open(args.results) as f:
        bop = json.load(f)["methods"][0]["bop19"]
    rows = inout.load_bop_results(args.csv)
    with open(os.path.join(args.root, "models", "models_info.json")) as f:
        models_info = {int(k): v for k, v in json.load(f).items()}
    models_dir = os.path.join(args.root, "models_eval")
    if not os.path.isdir(models_dir):
        models_dir = os.path.join(args.root, "models")
    obj_ids = sorted({e["obj_id"] for e in bop["estimates"]})

    scenes, depth_cache = {}, {}
    first = bop["estimates"][0]
    for e in bop["estimates"]:
        if e["scene"] not in scenes:
            d = os.path.join(args.root, "test", "{:06d}".format(e["scene"]))
            scenes[e["scene"]] = (vsd_scores_reference.load_json(os.path.join(d, "scene_gt.json")),
                                  vsd_scores_reference.load_json(
                                      os.path.join(d, "scene_camera.json")))
    depth0 = inout.load_depth(os.path.join(args.root, "test", "{:06d}".format(first["scene"]),
                                           "depth", "{:06d}.png".format(first["frame"])))
    h, w = depth0.shape
    ren = renderer.create_renderer(w, h, "vispy", mode="depth")
    gl_renderer = gl.glGetString(gl.GL_RENDERER).decode()
    gl_version = gl.glGetString(gl.GL_VERSION).decode()
    meshes = {}
    pren = posebench.Renderer(w, h)  # timed: vsd_poses
    pcmp = posebench.Renderer(w, h)  # the depth images compared, not timed
    for obj_id in obj_ids:
        path = os.path.join(models_dir, "obj_{:06d}.ply".format(obj_id))
        ren.add_object(obj_id, path)
        pren.add_object(obj_id, path)
        pcmp.add_object(obj_id, path)
        m = inout.load_ply(path)
        meshes[obj_id] = (np.ascontiguousarray(m["pts"], dtype=np.float64),
                          np.ascontiguousarray(m["faces"], dtype=np.int64))

    taus = [float(t) for t in np.arange(0.05, 0.51, 0.05)]
    delta = 15.0
    stats = {"union": 0, "differing": 0, "differing_on_edge": 0, "only_posebench": 0,
             "only_opengl": 0, "edge_pixels": 0, "max_abs_depth_diff_mm": 0.0,
             "max_rel_depth_diff": 0.0, "depth_diffs": [],
             "inside_over_1mm": 0, "inside_pixels": 0}
    t_gl = t_pb = cpu_gl = cpu_pb = 0.0  # wall; CPU of the whole process (llvmpipe's threads)
    t_arrays = cpu_arrays = 0.0  # the array path: render_depth twice and vsd
    calls = 0
    vsd_poses_differs = 0  # calls where vsd_poses and the array path's errors differ
    images_with_diff = 0
    max_err_diff = 0.0
    max_err_diff_pb_results = 0.0
    errors_changed = 0
    est_gl = []  # the estimates with bop_toolkit's renderer's errors
    # The pairs eval_calc_errors.py renders, in the results' order; the others get 1 per tau.
    pairs = []
    for e in bop["estimates"]:
        row = rows[e["csv_row"]]
        scene_gt, scene_camera = scenes[e["scene"]]
        vsd_gl = []
        est_gl.append(dict(e, vsd=vsd_gl))
        for i, gt_id in enumerate(e["gt_ids"]):
            gt = scene_gt[e["frame"]][gt_id]
            pair = {"R_e": row["R"], "t_e": row["t"], "R_g": np.array(gt["cam_R_m2c"]).reshape(3, 3),
                    "t_g": np.array(gt["cam_t_m2c"]).reshape(3, 1),
                    "frame": (e["scene"], e["frame"], scene_camera[e["frame"]]["depth_scale"]),
                    "K": np.array(scene_camera[e["frame"]]["cam_K"]).reshape(3, 3),
                    "diameter": models_info[e["obj_id"]]["diameter"], "obj_id": e["obj_id"],
                    "pb_result": e["vsd"][i], "out": vsd_gl, "slot": len(vsd_gl)}
            vsd_gl.append([1.0] * len(taus))
            if misc.overlapping_sphere_projections(0.5 * pair["diameter"], pair["t_e"].squeeze(),
                                                   pair["t_g"].squeeze()):
                pairs.append(pair)

    # Each path timed over a block of --block pairs, then the next path over the same block: a
    # path's calls follow each other as in its own evaluation, and the paths alternate every
    # block, so both see the same phase of the machine. --block 1: each pair's calls back to back
    # (bop_toolkit's, then posebench's right after llvmpipe's renders).
    for b0 in range(0, len(pairs), args.block):
        block = pairs[b0:b0 + args.block]
        for q in block:  # the depth images (each read once: the pairs come frame by frame)
            key = q["frame"]
            if key not in depth_cache:
                depth_cache.clear()
                p = os.path.join(args.root, "test", "{:06d}".format(key[0]), "depth",
                                 "{:06d}.png".format(key[1]))
                depth_cache[key] = inout.load_depth(p) * key[2]
            q["depth"] = depth_cache[key]
        for q in block:
            q["rec"] = Recorder(ren)
            start, cpu = time.perf_counter(), time.process_time()
            q["err_gl"] = pose_error.vsd(q["R_e"], q["t_e"], q["R_g"], q["t_g"], q["depth"], q["K"],
                                         delta, taus, True, q["diameter"], q["rec"], q["obj_id"],
                                         "step")
            t_gl += time.perf_counter() - start
            cpu_gl += time.process_time() - cpu
        for q in block:
            start, cpu = time.perf_counter(), time.process_time()
            q["err_pb"] = posebench.vsd_poses(q["R_e"], q["t_e"], q["R_g"], q["t_g"], q["depth"],
                                              q["K"], delta, taus, True, q["diameter"], pren,
                                              q["obj_id"], "step")
            t_pb += time.perf_counter() - start
            cpu_pb += time.process_time() - cpu
        for q in block:
            V, F = meshes[q["obj_id"]]
            start, cpu = time.perf_counter(), time.process_time()
            d_est = posebench.render_depth(V, F, q["R_e"], q["t_e"].ravel(), q["K"], w, h)
            d_gt = posebench.render_depth(V, F, q["R_g"], q["t_g"].ravel(), q["K"], w, h)
            q["err_arrays"] = posebench.vsd(d_est, d_gt, q["depth"], q["K"], delta, taus,
                                            q["diameter"])
            t_arrays += time.perf_counter() - start
            cpu_arrays += time.process_time() - cpu
        for q in block:
            K = q["K"]
            calls += 1
            vsd_poses_differs += q["err_pb"] != q["err_arrays"]
            d_est = pcmp.render_object(q["obj_id"], q["R_e"], q["t_e"], K[0, 0], K[1, 1],
                                       K[0, 2], K[1, 2])["depth"]
            d_gt = pcmp.render_object(q["obj_id"], q["R_g"], q["t_g"], K[0, 0], K[1, 1],
                                      K[0, 2], K[1, 2])["depth"]
            n_diff = compare_depth(d_est, q["rec"].depths[0], stats)
            n_diff += compare_depth(d_gt, q["rec"].depths[1], stats)
            images_with_diff += n_diff > 0
            err_gl, err_pb = q["err_gl"], q["err_pb"]
            diff = max(abs(a - b) for a, b in zip(err_gl, err_pb))
            max_err_diff = max(max_err_diff, diff)
            errors_changed += diff > 0
            max_err_diff_pb_results = max(max_err_diff_pb_results, max(
                abs(a - b) for a, b in zip(err_pb, q["pb_result"])))
            q["out"][q["slot"]] = [float(v) for v in err_gl]
            del q["rec"], q["depth"]  # the depth images

    # posebench's own path (VsdCalculator in evaluate: errors over the renders' bounds, the depth
    # PNGs read), per VSD call: the best difference of the evaluations with and without VSD.
    walls = {True: [], False: []}
    for _ in range(args.evaluate_runs):
        for with_vsd in (True, False):
            cmd = [os.path.join(args.build, "tools", "posebench"), "evaluate", "--dataset",
                   args.root, "--method", "M=bop:" + args.csv, "--metrics", "bop19",
                   "--bop-image-width", str(w), "--bop-vsd-delta", "15", "--allow-missing",
                   "--bootstrap", "0", "--threads", "1", "--out",
                   os.path.join(tmp, "evaluate.json")] + ([] if with_vsd else
                                                          ["--bop-without-vsd"])
            start = time.perf_counter()
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            walls[with_vsd].append(time.perf_counter() - start)
    evaluate_ms = (1000 * (min(walls[True]) - min(walls[False])) / max(calls, 1)
                   if args.evaluate_runs else None)

    ar_gl = vsd_scores_reference.ar_vsd(args.root, est_gl, pose_matching, score)
    ar_pb = vsd_scores_reference.ar_vsd(args.root, bop["estimates"], pose_matching, score)
    dd = np.concatenate(stats.pop("depth_diffs")) if stats["depth_diffs"] else np.zeros(1)
    summary = {
        "renderer": "bop_toolkit renderer_vispy (vispy {}, EGL {}), GL_RENDERER {!r}, {}".format(
            __import__("vispy").__version__, os.environ.get("EGL_PLATFORM"), gl_renderer,
            gl_version),
        "bop_toolkit": make_reference.BOP_TOOLKIT_COMMIT,
        "image": [w, h],
        "vsd_calls": calls,
        "ms_per_call_bop_toolkit_vispy": 1000 * t_gl / max(calls, 1),
        "ms_per_call_posebench_python": 1000 * t_pb / max(calls, 1),
        "ratio": t_gl / max(t_pb, 1e-12),
        "posebench_python_path": "vsd_poses with a posebench.Renderer",
        "renders_drawn": pren.renders_drawn,
        "renders_reused": pren.renders_reused,
        "ms_per_call_posebench_python_arrays": 1000 * t_arrays / max(calls, 1),
        "ratio_arrays": t_gl / max(t_arrays, 1e-12),
        "vsd_calls_where_vsd_poses_differs_from_arrays": vsd_poses_differs,
        "cpu_ms_per_call_bop_toolkit_vispy": 1000 * cpu_gl / max(calls, 1),
        "cpu_ms_per_call_posebench_python": 1000 * cpu_pb / max(calls, 1),
        "cpu_ms_per_call_posebench_python_arrays": 1000 * cpu_arrays / max(calls, 1),
        "llvmpipe_threads": os.environ.get("LP_NUM_THREADS", "default (one per CPU)"),
        "block": args.block,
        "ms_per_call_posebench_evaluate": evaluate_ms,
        "evaluate_wall_s_with_vsd": walls[True],
        "evaluate_wall_s_without_vsd": walls[False],
        "ratio_evaluate": (1000 * t_gl / max(calls, 1) / evaluate_ms
                           if evaluate_ms and evaluate_ms > 0 else None),
        "load_average": os.getloadavg()[0],
        "renders_compared": 2 * calls,
        "vsd_calls_with_a_differing_pixel": images_with_diff,
        "silhouette_pixels_union": stats["union"],
        "differing_pixels": stats["differing"],
        "differing_fraction_of_union": stats["differing"] / max(stats["union"], 1),
        "differing_on_silhouette_edge": stats["differing_on_edge"],
        "only_posebench": stats["only_posebench"],
        "only_opengl": stats["only_opengl"],
        "silhouette_edge_pixels": stats["edge_pixels"],
        "max_abs_depth_diff_mm_inside": stats["max_abs_depth_diff_mm"],
        "p99_abs_depth_diff_mm_inside": float(np.percentile(dd, 99)),
        "median_abs_depth_diff_mm_inside": float(np.median(dd)),
        "max_rel_depth_diff_inside": stats["max_rel_depth_diff"],
        "pixels_inside": stats["inside_pixels"],
        "pixels_inside_over_1mm": stats["inside_over_1mm"],
        "vsd_calls_with_a_changed_error": errors_changed,
        "max_abs_vsd_error_diff": max_err_diff,
        "max_abs_diff_python_vs_evaluate": max_err_diff_pb_results,
        "ar_vsd_opengl": ar_gl["average_recall"],
        "ar_vsd_posebench": ar_pb["average_recall"],
        "tp_counts_opengl": ar_gl["tp_counts"],
        "tp_counts_posebench": ar_pb["tp_counts"],
        "targets": ar_gl["targets_count"],
    }
    text = json.dumps(summary, indent=1, default=lambda o: o.item())
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()

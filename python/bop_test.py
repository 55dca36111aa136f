# posebench.render_depth, posebench.vsd, posebench.Renderer and posebench.vsd_poses
# (python/bop_bindings.cc, python/renderer_bindings.cc). The C++ functions behind them equal
# bop_toolkit's own renderer conventions and pose_error.vsd bit for bit
# (tests/vsd_reference_test.cc); here the bindings are checked to pass the arrays through: a
# square whose depth image is known by hand, VSD against a numpy transcription of
# pose_error.vsd (cost "step", visibility "bop19", bop_toolkit @ cea62d65), and the Renderer and
# vsd_poses against render_depth and vsd bit for bit.
import os

import numpy as np
import pytest

import posebench

K = np.array([[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]])


def square(half=50.0):
    vertices = np.array([[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0]])
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    return vertices, faces


def box(half=40.0):
    corners = np.array([[x, y, z] for x in (-half, half) for y in (-half, half)
                        for z in (-half, half)], float)
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    return corners, faces


def dist_image(depth):
    h, w = depth.shape
    xs, ys = np.meshgrid(np.arange(w), np.arange(h))
    x = (xs - K[0, 2]) / K[0, 0]
    y = (ys - K[1, 2]) / K[1, 1]
    d = depth.astype(np.float64)
    return np.sqrt((x * d) ** 2 + (y * d) ** 2 + d ** 2)


def vsd_numpy(depth_est, depth_gt, depth_test, delta, taus, diameter):
    dist_test, dist_gt, dist_est = dist_image(depth_test), dist_image(depth_gt), dist_image(depth_est)

    def visible(d_test, d_model):
        diff = d_model.astype(np.float32) - d_test.astype(np.float32)
        return np.logical_and(np.logical_or(diff <= delta, d_test == 0), d_model > 0)

    visib_gt = visible(dist_test, dist_gt)
    visib_est = np.logical_or(visible(dist_test, dist_est), np.logical_and(visib_gt, dist_est > 0))
    inter = np.logical_and(visib_gt, visib_est)
    union = np.logical_or(visib_gt, visib_est)
    if union.sum() == 0:
        return [1.0] * len(taus)
    dists = np.abs(dist_gt[inter] - dist_est[inter]) / diameter
    comp = union.sum() - inter.sum()
    return [(np.sum(dists >= tau) + comp) / float(union.sum()) for tau in taus]


def test_render_depth_of_a_square_facing_the_camera():
    vertices, faces = square()
    depth = posebench.render_depth(vertices, faces, np.eye(3), [0.0, 0.0, 500.0], K, 640, 480)
    assert depth.shape == (480, 640) and depth.dtype == np.float32
    # The square spans x, y in [270, 370] x [190, 290] px; pixel (x, y) samples (x+0.5, y+0.5).
    inside = np.zeros((480, 640), bool)
    inside[190:290, 270:370] = True
    assert np.all(depth[inside] == 500.0)
    assert np.all(depth[~inside] == 0.0)


def test_vsd_equals_the_formula_on_rendered_depth():
    vertices, faces = box()
    diameter = 40.0 * 2 * np.sqrt(3)
    rotation = np.array([[0.8, -0.6, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 1.0]])
    depth_gt = posebench.render_depth(vertices, faces, rotation, [10, -5, 600], K, 640, 480)
    # The test image: the object in front of a wall at 650 mm, partly occluded by a plate.
    depth_test = np.where(depth_gt > 0, depth_gt, 650.0).astype(np.float32)
    depth_test[:, :300] = np.minimum(depth_test[:, :300], 560.0)
    taus = list(np.arange(0.05, 0.51, 0.05))
    for shift in ([0, 0, 0], [4, 0, 0], [0, 12, 8], [30, 30, 0]):
        t_est = np.array([10, -5, 600]) + np.array(shift, float)
        depth_est = posebench.render_depth(vertices, faces, rotation, t_est, K, 640, 480)
        got = posebench.vsd(depth_est, depth_gt, depth_test, K, delta=15.0, diameter=diameter)
        want = vsd_numpy(depth_est, depth_gt, depth_test, 15.0, taus, diameter)
        assert got == pytest.approx(want, abs=1e-12), shift
    assert posebench.vsd(depth_gt, depth_gt, depth_test, K, diameter=diameter) == [0.0] * 10


def test_bad_arguments_say_what_was_expected():
    depth = np.zeros((4, 5), np.float32)
    with pytest.raises(posebench.InputError, match="expected one size"):
        posebench.vsd(depth, depth, np.zeros((4, 6)), K, diameter=1.0)
    with pytest.raises(posebench.InputError, match="diameter: expected > 0"):
        posebench.vsd(depth, depth, depth, K)
    vertices, faces = square()
    with pytest.raises(posebench.InputError, match=r"faces\[1\]: expected vertex indices"):
        posebench.render_depth(vertices, [[0, 1, 2], [0, 2, 9]], np.eye(3), [0, 0, 500], K, 8, 8)


def test_closed_surface_orientation_and_skipping_back_faces_keep_the_image():
    corners, faces = box()
    orientation = posebench.closed_surface_orientation(corners, faces)
    assert orientation in (-1, 1)
    # The box turned over is oriented the other way; an open square is no closed surface.
    assert posebench.closed_surface_orientation(corners, faces[:, ::-1]) == -orientation
    assert posebench.closed_surface_orientation(*square()) == 0
    rotation = np.array([[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]])
    drawn = posebench.render_depth(corners, faces, rotation, [10, -5, 600], K, 640, 480)
    skipped = posebench.render_depth(corners, faces, rotation, [10, -5, 600], K, 640, 480,
                                     closed_surface=orientation)
    assert (drawn > 0).sum() > 1000
    np.testing.assert_array_equal(drawn, skipped)
    # The wrong orientation skips the front faces: the back of the box shows, farther away.
    wrong = posebench.render_depth(corners, faces, rotation, [10, -5, 600], K, 640, 480,
                                   closed_surface=-orientation)
    assert (wrong > drawn).sum() > 0
    with pytest.raises(ValueError, match="closed_surface: expected -1, 0 or 1"):
        posebench.render_depth(corners, faces, rotation, [10, -5, 600], K, 640, 480,
                               closed_surface=2)


# posebench.Renderer and posebench.vsd_poses (python/renderer_bindings.cc).
FX, FY, CX, CY = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
TAUS = list(np.arange(0.05, 0.51, 0.05))  # eval_calc_errors.py's vsd_taus
TILT = np.array([[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]])
TURN = np.array([[0.8, -0.6, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 1.0]])


def render(renderer, obj_id, R, t):
    return renderer.render_object(obj_id, R, t, FX, FY, CX, CY)["depth"]


def test_renderer_render_object_equals_render_depth():
    corners, faces = box()
    sq_vertices, sq_faces = square()
    ren = posebench.Renderer(640, 480)
    assert (ren.width, ren.height) == (640, 480)
    ren.add_object(1, corners, faces)
    ren.add_object(7, sq_vertices, sq_faces)
    assert ren.closed_surface(1) == posebench.closed_surface_orientation(corners, faces) != 0
    assert ren.closed_surface(7) == 0
    ren.add_object(3, corners, faces, skip_back_faces=False)
    assert ren.closed_surface(3) == 0
    # bop_toolkit passes t as a (3,1) array; a pose partly out of the image; one behind it.
    poses = [(TILT, np.array([[10.0], [-5.0], [600.0]])), (TURN, [300.0, 0.0, 500.0]),
             (np.eye(3), [0.0, 0.0, -600.0])]
    first = None
    for obj_id, (v, f) in ((1, (corners, faces)), (3, (corners, faces)), (7, (sq_vertices, sq_faces))):
        for R, t in poses:
            got = render(ren, obj_id, R, t)
            assert got.shape == (480, 640) and got.dtype == np.float32
            want = posebench.render_depth(v, f, R, np.ravel(t), K, 640, 480)
            np.testing.assert_array_equal(got, want)
            first = got if first is None else first
    # Each call returns a new array: the first image is not overwritten by the later renders.
    np.testing.assert_array_equal(
        first, posebench.render_depth(corners, faces, TILT, [10, -5, 600], K, 640, 480))
    assert (first > 0).sum() > 1000
    # add_object with an id already there replaces the model (no stale render reused).
    ren.add_object(1, corners * 0.5, faces)
    np.testing.assert_array_equal(
        render(ren, 1, *poses[0]),
        posebench.render_depth(corners * 0.5, faces, TILT, [10, -5, 600], K, 640, 480))
    ren.remove_object(7)
    with pytest.raises(posebench.InputError, match="unknown object 7"):
        render(ren, 7, *poses[0])


def write_ascii_ply(path, vertices, faces):
    with open(path, "w") as f:
        f.write(f"ply\nformat ascii 1.0\nelement vertex {len(vertices)}\n"
                "property float x\nproperty float y\nproperty float z\n"
                f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
        f.writelines(f"{x:g} {y:g} {z:g}\n" for x, y, z in vertices)
        f.writelines(f"3 {a} {b} {c}\n" for a, b, c in faces)


def test_renderer_add_object_reads_a_ply_model(tmp_path):
    corners, faces = box()  # integer millimetres: exact in the PLY's float32
    path = tmp_path / "obj_000001.ply"
    write_ascii_ply(path, corners, faces)
    ren = posebench.Renderer(640, 480)
    ren.add_object(1, str(path))
    ren.add_object(2, path)  # os.PathLike
    want = posebench.render_depth(corners, faces, TILT, [10, -5, 600], K, 640, 480)
    assert (want > 0).sum() > 1000
    for obj_id in (1, 2):
        np.testing.assert_array_equal(render(ren, obj_id, TILT, [10, -5, 600]), want)
    with pytest.raises(posebench.InputError, match="cannot"):
        ren.add_object(3, str(tmp_path / "missing.ply"))


def test_vsd_poses_equals_vsd_of_render_depth():
    corners, faces = box()
    diameter = 40.0 * 2 * np.sqrt(3)
    R_gt, t_gt = TURN, np.array([[10.0], [-5.0], [600.0]])
    depth_gt = posebench.render_depth(corners, faces, R_gt, t_gt, K, 640, 480)
    depth_test = np.where(depth_gt > 0, depth_gt, 650.0).astype(np.float32)
    depth_test[:, :300] = np.minimum(depth_test[:, :300], 560.0)
    ren = posebench.Renderer(640, 480)
    ren.add_object(5, corners, faces)
    # The last estimate is out of the image: it renders nothing (the union is the ground
    # truth's visible mask, nothing intersects: 1 per tau).
    cases = [(TURN, [0, 0, 0]), (TURN, [4, 0, 0]), (TILT, [0, 12, 8]), (TILT, [30, 30, 0]),
             (TURN, [5000, 0, 0])]
    for normalized in (True, False):
        for R_est, shift in cases:
            t_est = t_gt + np.array(shift, float).reshape(3, 1)
            depth_est = posebench.render_depth(corners, faces, R_est, t_est, K, 640, 480)
            want = posebench.vsd(depth_est, depth_gt, depth_test, K, 15.0, TAUS, diameter,
                                 normalized)
            got = posebench.vsd_poses(R_est, t_est, R_gt, t_gt, depth_test, K, 15.0, TAUS,
                                      normalized, diameter, ren, 5, "step")
            assert got == want, (normalized, shift)
            if shift == [5000, 0, 0]:
                assert not depth_est.any() and got == [1.0] * len(TAUS)
            elif shift == [4, 0, 0] and normalized:
                assert 0.0 < got[0] < 1.0
    # Both renders empty: 1 per tau, as vsd gives on two empty images.
    away = [0.0, 0.0, -600.0]
    assert posebench.vsd_poses(TURN, away, TURN, away, depth_test, K, 15.0, TAUS, True, diameter,
                               ren, 5) == [1.0] * len(TAUS)


def test_vsd_poses_reuses_a_repeated_ground_truth_render():
    corners, faces = box()
    diameter = 40.0 * 2 * np.sqrt(3)
    t_gt = np.array([10.0, -5.0, 600.0])
    depth_test = posebench.render_depth(corners, faces, TURN, t_gt, K, 640, 480)
    depth_test = np.where(depth_test > 0, depth_test - 20.0, 650.0).astype(np.float32)
    estimates = [(TURN, t_gt + [3.0, 0, 0]), (TILT, t_gt), (TILT, t_gt + [0, 9.0, 0])]
    ren = posebench.Renderer(640, 480)
    ren.add_object(1, corners, faces)
    got = [posebench.vsd_poses(R, t, TURN, t_gt, depth_test, K, 15.0, TAUS, True, diameter, ren, 1)
           for R, t in estimates]
    # One ground-truth render for three estimates.
    assert (ren.renders_drawn, ren.renders_reused) == (4, 2)
    for (R, t), errors in zip(estimates, got):
        fresh = posebench.Renderer(640, 480)
        fresh.add_object(1, corners, faces)
        assert errors == posebench.vsd_poses(R, t, TURN, t_gt, depth_test, K, 15.0, TAUS, True,
                                             diameter, fresh, 1)
        depth_est = posebench.render_depth(corners, faces, R, t, K, 640, 480)
        depth_gt = posebench.render_depth(corners, faces, TURN, t_gt, K, 640, 480)
        assert errors == posebench.vsd(depth_est, depth_gt, depth_test, K, 15.0, TAUS, diameter)
    # A ground truth moved by the last bit, another K, a model replaced: each drawn again.
    R, t = estimates[0]
    t_moved = t_gt.copy()
    t_moved[2] = np.nextafter(t_moved[2], np.inf)
    K2 = K.copy()
    K2[0, 2] += 40.0
    drawn = ren.renders_drawn
    posebench.vsd_poses(R, t, TURN, t_moved, depth_test, K, 15.0, TAUS, True, diameter, ren, 1)
    assert ren.renders_drawn == drawn + 2
    want = posebench.vsd(posebench.render_depth(corners, faces, R, t, K2, 640, 480),
                         posebench.render_depth(corners, faces, TURN, t_gt, K2, 640, 480),
                         depth_test, K2, 15.0, TAUS, diameter)
    assert posebench.vsd_poses(R, t, TURN, t_gt, depth_test, K2, 15.0, TAUS, True, diameter,
                               ren, 1) == want
    ren.add_object(1, corners * 0.8, faces)
    want = posebench.vsd(posebench.render_depth(corners * 0.8, faces, R, t, K, 640, 480),
                         posebench.render_depth(corners * 0.8, faces, TURN, t_gt, K, 640, 480),
                         depth_test, K, 15.0, TAUS, diameter)
    assert posebench.vsd_poses(R, t, TURN, t_gt, depth_test, K, 15.0, TAUS, True, diameter,
                               ren, 1) == want


def ycbv_mesh_mm(name):
    """A YCB-Video textured.obj as bench/make_ycbv_sized_bop.py reads it: vertices in mm."""
    path = os.path.join(os.environ.get("POSEBENCH_DATA", ""), "ycbv", "models", name,
                        "textured.obj")
    if not os.path.isfile(path):
        return None
    v, f = [], []
    with open(path) as fh:
        for line in fh:
            if line.startswith("v "):
                v.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                idx = [int(c.split("/")[0]) - 1 for c in line.split()[1:]]
                f += [[idx[0], idx[i], idx[i + 1]] for i in range(1, len(idx) - 1)]
    return np.array(v) * 1000.0, np.array(f, dtype=np.int64)


@pytest.mark.skipif(ycbv_mesh_mm("002_master_chef_can") is None,
                    reason="POSEBENCH_DATA/ycbv/models absent: real-mesh check skipped")
@pytest.mark.parametrize("skip_back_faces", [True, False])
def test_renderer_and_vsd_poses_on_a_real_ycbv_mesh(skip_back_faces):
    v, f = ycbv_mesh_mm("002_master_chef_can")
    assert len(f) == 16384
    ren = posebench.Renderer(640, 480)
    ren.add_object(1, v, f, skip_back_faces=skip_back_faces)
    cs = ren.closed_surface(1)
    assert cs == (posebench.closed_surface_orientation(v, f) if skip_back_faces else 0)
    assert cs != 0 or not skip_back_faces  # the can is a closed surface: back faces skipped
    t_gt = np.array([20.0, -10.0, 800.0])
    depth_gt = posebench.render_depth(v, f, TILT, t_gt, K, 640, 480, closed_surface=cs)
    np.testing.assert_array_equal(render(ren, 1, TILT, t_gt), depth_gt)
    assert (depth_gt > 0).sum() > 5000
    depth_test = np.where(depth_gt > 0, depth_gt + 2.0, 1600.0).astype(np.float32)
    depth_test[240:, :] = np.minimum(depth_test[240:, :], 700.0)
    diameter = 172.0
    for R, shift in ((TILT, [0, 0, 0]), (TILT, [6, -4, 10]), (TURN, [0, 0, 0]), (TURN, [0, 0, 4000])):
        t = t_gt + shift
        depth_est = posebench.render_depth(v, f, R, t, K, 640, 480, closed_surface=cs)
        np.testing.assert_array_equal(render(ren, 1, R, t), depth_est)
        assert posebench.vsd_poses(R, t, TILT, t_gt, depth_test, K, 15.0, TAUS, True, diameter,
                                   ren, 1) == posebench.vsd(depth_est, depth_gt, depth_test, K,
                                                            15.0, TAUS, diameter)


def test_renderer_and_vsd_poses_bad_input_say_what_was_expected():
    corners, faces = box()
    ren = posebench.Renderer(64, 48)
    ren.add_object(1, corners, faces)
    depth = np.zeros((48, 64), np.float32)
    t = [0.0, 0.0, 500.0]
    k_small = np.array([[50.0, 0.0, 32.0], [0.0, 50.0, 24.0], [0.0, 0.0, 1.0]])

    def vsd_poses(**kw):
        args = dict(R_est=np.eye(3), t_est=t, R_gt=np.eye(3), t_gt=t, depth_test=depth, K=k_small,
                    delta=15.0, taus=TAUS, normalized_by_diameter=True, diameter=100.0,
                    renderer=ren, obj_id=1)
        args.update(kw)
        return posebench.vsd_poses(**args)

    with pytest.raises(posebench.InputError, match="expected image sizes"):
        posebench.Renderer(0, 48)
    with pytest.raises(posebench.InputError, match=r"obj_id: unknown object 2 \(expected one "
                                                   r"added by add_object: 1\)"):
        ren.render_object(2, np.eye(3), t, FX, FY, CX, CY)
    with pytest.raises(posebench.InputError, match="R: expected a \\(3,3\\)"):
        ren.render_object(1, np.eye(2), t, FX, FY, CX, CY)
    with pytest.raises(posebench.InputError, match="fx, fy, cx, cy: expected fx, fy > 0"):
        ren.render_object(1, np.eye(3), t, 0.0, FY, CX, CY)
    with pytest.raises(posebench.InputError, match="faces missing"):
        ren.add_object(2, corners)
    with pytest.raises(posebench.InputError, match=r"faces\[0\]: expected vertex indices"):
        ren.add_object(2, corners, [[0, 1, 8]])
    with pytest.raises(posebench.InputError, match="model: expected a model path"):
        ren.add_object(2, 5)
    with pytest.raises(posebench.InputError, match="unknown object 3"):
        ren.remove_object(3)
    with pytest.raises(posebench.InputError, match="cost_type: expected 'step'"):
        vsd_poses(cost_type="tlinear")
    with pytest.raises(posebench.InputError, match="renderer: expected a posebench.Renderer"):
        vsd_poses(renderer=object())
    with pytest.raises(posebench.InputError, match="depth_test: expected the renderer's size "
                                                   "48x64"):
        vsd_poses(depth_test=np.zeros((48, 63), np.float32))
    with pytest.raises(posebench.InputError, match="R_gt: expected a \\(3,3\\)"):
        vsd_poses(R_gt=np.eye(4))
    with pytest.raises(posebench.InputError, match="t_est: expected 3 numbers"):
        vsd_poses(t_est=[1.0, 2.0])
    with pytest.raises(posebench.InputError, match="diameter: expected > 0"):
        vsd_poses(diameter=0.0)
    with pytest.raises(posebench.InputError, match="unknown object 9"):
        vsd_poses(obj_id=9)
    assert vsd_poses() == [0.0] * len(TAUS)  # the well-formed call
    assert ren.renders_drawn == 2

# posebench.render_depth and posebench.vsd (python/bop_bindings.cc). The C++ functions behind
# them equal bop_toolkit's own renderer conventions and pose_error.vsd bit for bit
# (tests/vsd_reference_test.cc); here the bindings are checked to pass the arrays through: a
# square whose depth image is known by hand, and VSD against a numpy transcription of
# pose_error.vsd (cost "step", visibility "bop19", bop_toolkit @ cea62d65).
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

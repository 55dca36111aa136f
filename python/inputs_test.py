# What Python users pass (issue 28 item 15): array-likes as numpy takes them (lists, int arrays,
# objects with __array__ such as CPU torch tensors), a str where a list of str is expected, bytes
# names, errors that name the Python parameter, useful reprs, threads=-1 refused.
import numpy as np
import pytest

import posebench


class Tensor:
    """Stands in for a CPU torch tensor: numpy converts it through __array__."""

    def __init__(self, array):
        self._array = np.asarray(array, dtype=np.float32)

    def __array__(self, dtype=None, copy=None):
        return self._array if dtype is None else self._array.astype(dtype)


@pytest.fixture(scope="module")
def cube():
    rng = np.random.default_rng(3)
    points = rng.uniform(-0.05, 0.05, size=(200, 3))
    return posebench.Models.from_points({"cube": points, "024_bowl": points * 2})


def test_array_likes_give_the_same_errors_as_float_arrays(cube):
    q = np.array([[1.0, 0.0, 0.0, 0.0], [0.9, 0.1, 0.0, 0.0]])
    t = np.array([[0.0, 0.0, 1.0], [0.01, 0.0, 1.0]])
    expected = cube.adds("cube", q, t, q[::-1].copy(), t[::-1].copy())
    lists = cube.adds("cube", q.tolist(), t.tolist(), q[::-1].tolist(), t[::-1].tolist())
    np.testing.assert_array_equal(lists, expected)
    ints = cube.add("cube", np.array([[1, 0, 0, 0]] * 2), np.array([[0, 0, 1]] * 2),
                    np.array([[1, 0, 0, 0]] * 2), np.array([[0, 0, 2]] * 2))
    np.testing.assert_allclose(ints, [1.0, 1.0])
    tensor = cube.adds("cube", Tensor(q), Tensor(t), Tensor(q[::-1]), Tensor(t[::-1]))
    np.testing.assert_allclose(tensor, expected, atol=1e-6)
    assert posebench.auc([0.01, 0.02]) == posebench.auc(np.array([0.01, 0.02]))
    assert posebench.auc(Tensor([0.01, 0.02])) == pytest.approx(posebench.auc([0.01, 0.02]))
    np.testing.assert_allclose(posebench.trans_err([[0, 0, 1]], [[0, 0, 0]]), [1.0])
    np.testing.assert_allclose(posebench.rot_err_deg([[1, 0, 0, 0]], [[1, 0, 0, 0]]), [0.0])
    k = [[1000, 0, 320], [0, 1000, 240], [0, 0, 1]]
    assert cube.proj_err("cube", k, q, t, q, t).tolist() == [0.0, 0.0]
    from_lists = posebench.Models.from_points({"c": [[0, 0, 0], [1, 0, 0]]})
    assert from_lists.points("c").tolist() == [[0, 0, 0], [1, 0, 0]]


def test_names_as_str_bytes_and_lists(cube):
    q = np.array([[1.0, 0.0, 0.0, 0.0]])
    t = np.array([[0.0, 0.0, 1.0]])
    assert cube.adds(b"024_bowl", q, t, q, t).tolist() == [0.0]
    assert cube.adds([b"024_bowl"], q, t, q, t).tolist() == [0.0]
    assert cube.adds(np.array(["cube"]), q, t, q, t).tolist() == [0.0]
    with pytest.raises(TypeError, match=r"^obj: expected a str or a list of str, got item 0 of "
                                        r"type int"):
        cube.adds([48], q, t, q, t)


def test_wrong_kinds_raise_type_errors_naming_the_parameter(cube):
    q = np.array([[1.0, 0.0, 0.0, 0.0]])
    t = np.array([[0.0, 0.0, 1.0]])
    with pytest.raises(TypeError, match="^R_est: expected an array of numbers"):
        cube.adds("cube", [["a", "b", "c", "d"]], t, q, t)
    with pytest.raises(TypeError, match="^errors: expected an array of numbers"):
        posebench.auc([1j])
    with pytest.raises(TypeError, match="^obj: expected a str or a list of str"):
        cube.adds(3, q, t, q, t)


def test_threads_minus_one_is_refused(cube):
    q = np.array([[1.0, 0.0, 0.0, 0.0]])
    t = np.array([[0.0, 0.0, 1.0]])
    for call in (cube.add, cube.adds):
        with pytest.raises(posebench.InputError, match=r"^threads = -1: expected 0 \(every core\)"):
            call("cube", q, t, q, t, threads=-1)


def test_reprs(cube, synth_dataset):
    assert repr(cube) == "<posebench.Models: 2 models (024_bowl, cube)>"
    root, _ = synth_dataset
    assert repr(posebench.Dataset(root)) == f"<posebench.Dataset '{root}' (ycbv layout, 21 classes)>"


def test_gate_takes_a_str_for_a_list_of_str(cli_results):
    path, cli = cli_results
    verdict = posebench.gate(path, cli, metrics="adds_auc", objects="ALL", methods=(
        cli["methods"][0]["name"]), floors="adds_auc>=1")
    assert verdict["passed"]
    assert {c["metric"] for c in verdict["checks"]} <= {"adds_auc"}
    assert {c["object"] for c in verdict["checks"]} == {"ALL"}
    with pytest.raises(TypeError, match="^max_drop: expected a number or None, got str"):
        posebench.gate(path, cli, max_drop="1")
    with pytest.raises(posebench.InputError, match="^floors 'x': expected"):
        posebench.gate(path, cli, floors="x")


def test_evaluate_errors_name_the_python_parameters(synth_dataset, tmp_path):
    root, specs = synth_dataset
    with pytest.raises(posebench.InputError, match="dataset: expected a folder") as error:
        posebench.evaluate(str(tmp_path / "absent"), specs)
    assert "--dataset" not in str(error.value)
    with pytest.raises(posebench.InputError, match="^methods") as error:
        posebench.evaluate(root, ["no-equals-sign"])
    assert "--method" not in str(error.value)


def test_other_float_dtypes_are_converted(cube):
    q = np.array([[1.0, 0.0, 0.0, 0.0]])
    t = np.array([[0.0, 0.0, 1.0]])
    t2 = np.array([[0.0, 0.0, 2.0]])
    for dtype in (">f8", "<f2", np.longdouble, np.uint8, bool):
        got = cube.add("cube", q.astype(dtype), t.astype(dtype), q, t2)
        np.testing.assert_allclose(got, [1.0], err_msg=str(dtype))
    assert "cube" in cube and b"cube" in cube


def test_paths_as_pathlib(synth_dataset, cli_results):
    import pathlib
    root, _ = synth_dataset
    assert posebench.Dataset(pathlib.Path(root)).root == root
    assert len(posebench.Models.from_dir(pathlib.Path(root))) == 21
    path, cli = cli_results
    assert posebench.load_results(pathlib.Path(path)) == cli
    with pytest.raises(TypeError, match="^root: expected a str, got int"):
        posebench.Dataset(3)

"""The A, B and C_i matrices (thesis §2.4.1.2), single and grouped."""

import numpy as np
import pytest

from modelassess.sensitivity.designs import (
    base_matrices,
    check_groups,
    saltelli_matrices,
    split_outputs,
    stack_design,
)
from modelassess.uncertainty.distributions import Normal, Uniform


def _ab(n=6, k=4):
    a = np.arange(n * k, dtype=float).reshape(n, k)
    return a, -a - 1


def test_c_i_takes_every_column_from_a_except_column_i_from_b():
    a, b = _ab()
    c = saltelli_matrices(a, b)
    assert c.shape == (4, 6, 4)
    for i in range(4):
        others = [j for j in range(4) if j != i]
        np.testing.assert_array_equal(c[i][:, i], b[:, i])
        np.testing.assert_array_equal(c[i][:, others], a[:, others])


def test_grouped_c_i_moves_the_group_columns_as_a_block():
    a, b = _ab()
    c = saltelli_matrices(a, b, groups=[[1, 2], [0, 1, 2, 3], [3]])
    assert c.shape == (3, 6, 4)
    np.testing.assert_array_equal(c[0][:, [1, 2]], b[:, [1, 2]])
    np.testing.assert_array_equal(c[0][:, [0, 3]], a[:, [0, 3]])
    np.testing.assert_array_equal(c[1], b)  # a group of every input: C = B
    np.testing.assert_array_equal(c[2], saltelli_matrices(a, b)[3])


def test_inputs_are_not_modified():
    a, b = _ab()
    a0, b0 = a.copy(), b.copy()
    saltelli_matrices(a, b, [[0, 1]])
    np.testing.assert_array_equal(a, a0)
    np.testing.assert_array_equal(b, b0)


@pytest.mark.parametrize(
    ("groups", "needle"),
    [
        ([], "at least one group"),
        ([[0], []], r"groups\[1\]: expected at least one column"),
        ([[0, 0]], "distinct column indices"),
        ([[4]], r"column indices in 0..3, found 4"),
        ([[-1]], "found -1"),
    ],
)
def test_bad_groups(groups, needle):
    with pytest.raises(ValueError, match=needle):
        check_groups(groups, 4)


def test_shape_mismatch():
    a, b = _ab()
    with pytest.raises(ValueError, match="same shape"):
        saltelli_matrices(a, b[:, :3])


@pytest.mark.parametrize("method", ["sobol", "lhs", "random"])
def test_base_matrices_come_from_one_design_of_twice_the_dimension(method):
    dists = [Uniform(0, 1), Uniform(0, 1), Normal(0, 1)]
    a, b = base_matrices(dists, 256, seed=4, method=method)
    assert a.shape == b.shape == (256, 3)
    again = base_matrices(dists, 256, seed=4, method=method)
    np.testing.assert_array_equal(a, again[0])
    np.testing.assert_array_equal(b, again[1])
    assert abs(np.corrcoef(a[:, 0], b[:, 0])[0, 1]) < 0.2  # independent halves
    if method == "lhs":  # both halves are Latin hypercubes
        for x in (a[:, 0], b[:, 1]):
            np.testing.assert_array_equal(np.sort(np.floor(x * 256)), np.arange(256))


def test_stack_and_split_round_trip():
    a, b = _ab()
    c = saltelli_matrices(a, b)
    rows = stack_design(a, b, c)
    assert rows.shape == ((4 + 2) * 6, 4)
    y_a, y_b, y_c = split_outputs(rows[:, 0], 6)
    np.testing.assert_array_equal(y_a, a[:, 0])
    np.testing.assert_array_equal(y_b, b[:, 0])
    np.testing.assert_array_equal(y_c, c[:, :, 0])
    with pytest.raises(ValueError, match="outputs"):
        split_outputs(rows[:-1, 0], 6)

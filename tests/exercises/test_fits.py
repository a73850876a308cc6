"""Least-squares lines and R^2: known answers by hand."""

import numpy as np
import pytest

from exercises.fits import line_fit


def test_points_on_a_line_fit_it_exactly():
    fit = line_fit([1, 2, 3, 4], [5, 7, 9, 11])  # y = 3 + 2 x
    assert fit["slope"] == pytest.approx(2.0) and fit["intercept"] == pytest.approx(3.0)
    assert fit["r2"] == pytest.approx(1.0) and fit["points"] == 4


def test_r2_of_three_points_by_hand():
    # (0, 0), (1, 2), (2, 1): slope 1/2, intercept 1/2; residuals -1/2, 1, -1/2, so the
    # residual sum of squares is 3/2 against a total of 2 around the mean 1: R^2 = 1/4.
    fit = line_fit([0, 1, 2], [0, 2, 1])
    assert (fit["slope"], fit["intercept"]) == pytest.approx((0.5, 0.5))
    assert fit["r2"] == pytest.approx(0.25)


def test_no_trend_has_r2_near_zero_and_a_flat_line_one():
    # Symmetric about x = 2: the best line is flat and explains nothing of the ups and downs.
    fit = line_fit([0, 1, 2, 3, 4], [1, 3, 1, 3, 1])
    assert fit["slope"] == pytest.approx(0.0, abs=1e-12) and fit["r2"] == pytest.approx(0.0)
    assert line_fit([0, 1, 2], [4, 4, 4])["r2"] == 1.0


def test_no_line_through_one_x_and_bad_input():
    assert line_fit([2, 2, 2], [1, 2, 3]) is None
    with pytest.raises(ValueError, match="1-D of one length"):
        line_fit([1, 2], [1, 2, 3])
    with pytest.raises(ValueError, match="finite"):
        line_fit([1, 2, np.nan], [1, 2, 3])

"""Print sizes: fractions of the writeup's 17.0 cm text width, in inches; no font below 8 pt."""

import pytest

import print_size


def test_width_is_a_fraction_of_the_text_width_in_inches():
    assert print_size.width(1.0) == pytest.approx(6.6929, abs=1e-4)  # 17.0 cm
    assert print_size.width(0.5) == pytest.approx(8.5 / 2.54)
    for bad in (0, -0.5, 1.01):
        with pytest.raises(ValueError, match="fraction of the text width"):
            print_size.width(bad)


def test_default_sizes_print_at_eight_points_at_least():
    sizes = [v for k, v in print_size.RC.items() if "size" in k]
    assert len(sizes) == len(print_size.RC) and min(sizes) == print_size.SMALL == 8.0

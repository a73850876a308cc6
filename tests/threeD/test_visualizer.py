"""The 3-D pictures: a path's GIF has one frame per step of at most ``step`` radians."""

import imageio.v3 as iio
import numpy as np

from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS
from threeD.visualizer import save_path_gif


def test_path_gif(tmp_path):
    params = UR5e_PARAMS()
    path = np.array([np.zeros(6), [0.2, -0.2, 0, 0, 0, 0]])
    gif = save_path_gif(tmp_path / "p.gif", Transform(params), Environment(1), path, step=0.1)
    frames = iio.imread(gif, index=None)
    assert frames.shape[0] == 4  # start and 3 steps of at most 0.1 rad over 0.283 rad
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.gif"]  # no temporary left

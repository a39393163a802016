"""The simulated camera: perspective, occlusion, signs drawn on wall faces, seeded noise."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pico_fsm.messages import Pose
from pico_fsm.sim.camera import Camera, CameraParams, sign_in_view
from pico_fsm.sim.laser import RayCaster
from pico_fsm.sim.maze import Maze, Rect
from pico_fsm.sim.signs import Sign
from pico_fsm.sim.simconfig import load_sim_config

# A wall across x = 3 .. 3.1 facing -x, a sign on it at y = 0.
WALL = Rect(3.0, -2.0, 3.1, 2.0)
SIGN = Sign(3.0, 0.0, 180.0, "right", 0.3)
EXACT = dataclasses.replace(CameraParams(), noise=False)


def _camera(walls=(WALL,), signs=(SIGN,), params: CameraParams = EXACT) -> Camera:
    return Camera(params, RayCaster(list(walls)), signs)


def _red(rgb: np.ndarray) -> np.ndarray:
    r, g, b = (rgb[..., i].astype(int) for i in range(3))
    return (r > 150) & (g < 80) & (b < 80)


def test_frame_is_an_rgb8_image_stamped_with_simulated_time() -> None:
    img = _camera().render(Pose(0.0, 0.0, 0.0), stamp=1.25)
    assert img.data.shape == (180, 240, 3) and img.data.dtype == np.uint8
    assert (img.encoding, img.step, img.stamp) == ("rgb8", 720, 1.25)


def test_camera_settings_come_from_robot_yaml_and_default_off() -> None:
    assert load_sim_config().camera == CameraParams()
    assert CameraParams().enabled is False


def test_sign_ahead_is_a_red_arrow_in_the_middle_and_shrinks_with_distance() -> None:
    cam = _camera()
    near = _red(cam.render(Pose(1.5, 0.0, 0.0)).data)
    far = _red(cam.render(Pose(0.0, 0.0, 0.0)).data)
    assert near.sum() > 3 * far.sum() > 0
    cols = np.nonzero(near.any(axis=0))[0]
    assert abs((cols.min() + cols.max()) / 2 - cam.info.cx) < 3
    # Twice as far: half as wide (pinhole perspective).
    width = {
        d: np.ptp(np.nonzero(_red(cam.render(Pose(3.0 - d, 0, 0)).data).any(0))[0]) for d in (1, 2)
    }
    assert width[1] == pytest.approx(2 * width[2], rel=0.1)


def test_arrow_head_is_on_the_side_it_points_to() -> None:
    for points, head_right in (("right", True), ("left", False)):
        cam = _camera(signs=(dataclasses.replace(SIGN, points=points),))
        red = _red(cam.render(Pose(1.5, 0.0, 0.0)).data)
        heights = red.sum(axis=0)
        cols = np.nonzero(heights)[0]
        mid = (cols.min() + cols.max()) // 2
        assert bool(heights[mid:].sum() > heights[:mid].sum()) is head_right


def test_a_wall_in_between_hides_the_sign_and_its_back_is_blank() -> None:
    blocker = Rect(2.0, -0.1, 2.1, 0.1)
    hidden = _camera(walls=(WALL, blocker)).render(Pose(0.5, 0.0, 0.0)).data
    assert not _red(hidden).any()
    behind = _camera().render(Pose(4.5, 0.0, math.pi)).data  # looking at the wall's back
    assert not _red(behind).any()
    assert sign_in_view(EXACT, Pose(0.5, 0, 0), SIGN, RayCaster([WALL, blocker])) is None
    seen = sign_in_view(EXACT, Pose(0.5, 0, 0), SIGN, RayCaster([WALL]))
    assert seen == pytest.approx((0.0, 2.5))


def test_sign_seen_off_axis_is_foreshortened() -> None:
    cam = _camera()
    square = _red(cam.render(Pose(1.0, 0.0, 0.0)).data)
    # 45° off the sign's axis, the same distance, turned to look at it.
    d = 2.0 / math.sqrt(2)
    oblique = _red(cam.render(Pose(3.0 - d, -d, math.pi / 4)).data)
    w_square = np.ptp(np.nonzero(square.any(0))[0])
    w_oblique = np.ptp(np.nonzero(oblique.any(0))[0])
    assert w_oblique == pytest.approx(w_square * math.cos(math.pi / 4), rel=0.15)


def test_noise_is_seeded_and_varies_brightness() -> None:
    cam = _camera(params=CameraParams())
    a = cam.render(Pose(1.0, 0.0, 0.0), rng=np.random.default_rng(3)).data
    b = _camera(params=CameraParams()).render(Pose(1.0, 0, 0), rng=np.random.default_rng(3)).data
    c = cam.render(Pose(1.0, 0.0, 0.0), rng=np.random.default_rng(4)).data
    exact = _camera().render(Pose(1.0, 0.0, 0.0)).data
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert 2.0 < np.abs(a.astype(float) - exact).mean() < 40.0


def test_walls_recede_in_perspective() -> None:
    maze = Maze("corridor", (Rect(-1, 0.5, 10, 0.6), Rect(-1, -0.6, 10, -0.5)), Pose(0, 0, 0))
    img = Camera(EXACT, RayCaster(list(maze.walls))).render(Pose(0.0, 0.0, 0.0)).data
    grey = img.mean(axis=2)
    # The wall's top edge: rows of ceiling above it are fewer at the image's edge (near wall)
    # than towards the middle (far wall).
    ceiling = grey > 200
    assert ceiling[:, 5].sum() < ceiling[:, 140].sum()


def test_frames_culled_for_having_no_sign_in_view_have_no_red() -> None:
    from pico_fsm.paths import MAZES_DIR
    from pico_fsm.sim.camera import signs_maybe_in_view
    from pico_fsm.sim.maze import load_maze

    maze = load_maze(MAZES_DIR / "signs_demo.yaml")
    cam = Camera(EXACT, RayCaster(list(maze.walls)), maze.signs)
    rng = np.random.default_rng(7)
    culled = shown = 0
    for _ in range(300):
        pose = Pose(
            float(rng.uniform(0.2, 4.8)),
            float(rng.uniform(0.2, 4.8)),
            float(rng.uniform(-3.14, 3.14)),
        )
        if maze.in_wall(pose.x, pose.y, 0.1):
            continue
        red = _red(cam.render(pose).data).any()
        if signs_maybe_in_view(EXACT, pose, maze.signs):
            shown += bool(red)
        else:
            culled += 1
            assert not red, pose
    assert culled > 80 and shown > 10  # of 300 poses in signs_demo (five signs)

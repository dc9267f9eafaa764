"""The plan view of a world: every body as a circle or an oriented box (no pybullet).

Every body in a world is a vertical prism, so both engines meet the world in plan: the ray
sensors (:func:`PlanScene.cast_rays`, for either engine) and the kinematic engine's collisions
(:mod:`lfbullet.sim.contact`). Shapes carry their contact kind and world-file index, so a
contact names what was hit the same way in both engines.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfbullet.sim import raycast
from lfbullet.sim.epuck import BODY_RADIUS_M, IR_HEIGHT_M
from lfbullet.sim.interface import KIND_OBSTACLE, KIND_WALL
from lfbullet.world.spec import ObstacleSpec, WorldSpec


def wall_specs(world: WorldSpec) -> list[ObstacleSpec]:
    """The arena's four walls as box obstacles whose inner faces are the arena's edges."""
    if not world.arena.walls:
        return []
    w, h = world.arena.size
    t, height = world.arena.wall_thickness, world.arena.wall_height
    return [
        ObstacleSpec(shape="box", center=(cx, cy), size=(sx, sy), height=height)
        for cx, cy, sx, sy in (
            (0.0, 0.5 * (h + t), w + 2 * t, t),
            (0.0, -0.5 * (h + t), w + 2 * t, t),
            (0.5 * (w + t), 0.0, t, h),
            (-0.5 * (w + t), 0.0, t, h),
        )
    ]


@dataclass(frozen=True)
class PlanScene:
    """Static circles and boxes (walls included) and the moving obstacles' shapes.

    ``*_kind`` / ``*_index`` say what each static shape is (wall or obstacle) and its index in
    ``world.obstacles`` (-1 for walls). Moving obstacles keep their world-file order; their
    centres are given per call since they move.
    """

    circles: raycast.Circles
    circle_index: np.ndarray
    boxes: raycast.Boxes
    box_kind: np.ndarray
    box_index: np.ndarray
    moving_is_circle: np.ndarray
    moving_circles: raycast.Circles  # centres unused (zeros): radii of the moving cylinders
    moving_boxes: raycast.Boxes  # centres unused (zeros): extents and yaws of the moving boxes
    moving_index: np.ndarray

    @classmethod
    def of(cls, world: WorldSpec, min_height: float = 0.0) -> PlanScene:
        """The scene of ``world``: static obstacles taller than ``min_height``, every wall and
        every moving obstacle (rays at sensor height pass over lower static obstacles)."""
        static = [
            (i, o)
            for i, o in enumerate(world.obstacles)
            if o.motion is None and o.height > min_height
        ]
        moving = [(i, o) for i, o in enumerate(world.obstacles) if o.motion is not None]
        circles = [(i, o) for i, o in static if o.shape == "cylinder"]
        boxes = [(-1, o) for o in wall_specs(world)] + [
            (i, o) for i, o in static if o.shape == "box"
        ]
        return cls(
            circles=_circles([o for _, o in circles]),
            circle_index=np.array([i for i, _ in circles], dtype=int),
            boxes=_boxes([o for _, o in boxes]),
            box_kind=np.array([KIND_WALL if i < 0 else KIND_OBSTACLE for i, _ in boxes]),
            box_index=np.array([i for i, _ in boxes], dtype=int),
            moving_is_circle=np.array([o.shape == "cylinder" for _, o in moving], dtype=bool),
            moving_circles=_circles([o for _, o in moving if o.shape == "cylinder"]),
            moving_boxes=_boxes([o for _, o in moving if o.shape == "box"]),
            moving_index=np.array([i for i, _ in moving], dtype=int),
        )

    def moving_shapes(self, moving_xy: np.ndarray) -> tuple[raycast.Circles, raycast.Boxes]:
        """The moving obstacles as circles and boxes centred at ``moving_xy`` (M, 2)."""
        circles = raycast.Circles(moving_xy[self.moving_is_circle], self.moving_circles.radii)
        boxes = raycast.Boxes(
            moving_xy[~self.moving_is_circle], self.moving_boxes.half, self.moving_boxes.yaw
        )
        return circles, boxes

    def shapes(self, moving_xy: np.ndarray) -> tuple[raycast.Circles, raycast.Boxes]:
        """Every shape of the scene (static, and moving at ``moving_xy``) as one set of circles
        and one of boxes (without moving obstacles: the static sets themselves)."""
        if not len(self.moving_index):
            return self.circles, self.boxes
        moving_circles, moving_boxes = self.moving_shapes(moving_xy)
        circles = raycast.Circles(
            np.vstack([self.circles.centres, moving_circles.centres]),
            np.concatenate([self.circles.radii, moving_circles.radii]),
        )
        boxes = raycast.Boxes(
            np.vstack([self.boxes.centres, moving_boxes.centres]),
            np.vstack([self.boxes.half, moving_boxes.half]),
            np.concatenate([self.boxes.yaw, moving_boxes.yaw]),
        )
        return circles, boxes

    def cast_rays(
        self,
        origins: np.ndarray,
        directions: np.ndarray,
        lengths: np.ndarray,
        owners: np.ndarray,
        robot_xy: np.ndarray,
        moving_xy: np.ndarray,
        headings: np.ndarray | None = None,
        trees: raycast.PointTree | None = None,
    ) -> np.ndarray:
        """Hit fraction (1: nothing within ``lengths``) of horizontal rays at sensor height.

        ``origins``/``directions`` are (M, 2) plan-view starts and unit directions, ``owners``
        the robot each ray belongs to, ``robot_xy`` every robot's centre (robots are circles of
        the body radius) and ``moving_xy`` the moving obstacles' centres now; ``headings``
        the rays' angles if known, ``trees`` a cache of the robots' k-d tree
        (:func:`lfbullet.sim.raycast.cast`).
        """
        circles, boxes = self.shapes(moving_xy)
        return raycast.cast(
            origins,
            directions,
            lengths,
            owners,
            robot_xy,
            circles,
            boxes,
            BODY_RADIUS_M,
            headings,
            trees,
        )


def _circles(obstacles: list[ObstacleSpec]) -> raycast.Circles:
    return raycast.Circles(
        np.array([o.center or (0.0, 0.0) for o in obstacles], dtype=float).reshape(-1, 2),
        np.array([o.radius for o in obstacles], dtype=float),
    )


def _boxes(obstacles: list[ObstacleSpec]) -> raycast.Boxes:
    return raycast.Boxes(
        np.array([o.center or (0.0, 0.0) for o in obstacles], dtype=float).reshape(-1, 2),
        0.5 * np.array([o.size for o in obstacles], dtype=float).reshape(-1, 2),
        np.array([o.yaw for o in obstacles], dtype=float),
    )


_FAR_AWAY_M = 1e6  # where ray tests look for a removed robot


class PlanViewSensing:
    """What both engines share: ray sensors solved in the plan-view scene, removed robots unseen.

    An engine calls :meth:`_init_sensing` once and implements ``moving_obstacle_positions()``;
    it marks removed robots in ``self._removed``.
    """

    _ray_scene: PlanScene
    _removed: np.ndarray
    _trees: raycast.PointTree

    def _init_sensing(self, world: WorldSpec) -> None:
        """The scene the rays see (static obstacles above sensor height, walls, movers)."""
        self._ray_scene = PlanScene.of(world, min_height=IR_HEIGHT_M)
        self._removed = np.zeros(len(world.robots), dtype=bool)
        self._trees = raycast.PointTree()  # the robots' k-d tree, kept while they stand still

    def moving_obstacle_positions(self) -> np.ndarray:
        raise NotImplementedError

    @property
    def removed(self) -> np.ndarray:
        """(N,) which robots have been removed (read-only copy)."""
        return self._removed.copy()

    def cast_rays(
        self,
        origins: np.ndarray,
        directions: np.ndarray,
        lengths: np.ndarray,
        owners: np.ndarray,
        robot_xy: np.ndarray,
        headings: np.ndarray | None = None,
    ) -> np.ndarray:
        """Hit fraction of horizontal rays at sensor height, solved exactly in plan."""
        if self._removed.any():
            robot_xy = np.where(self._removed[:, None], _FAR_AWAY_M, robot_xy)  # nothing to see
        moving = self.moving_obstacle_positions()
        return self._ray_scene.cast_rays(
            origins, directions, lengths, owners, robot_xy, moving, headings, self._trees
        )

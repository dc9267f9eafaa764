"""Arena floor, walls and obstacles as pybullet bodies, and the motion of moving obstacles.

Static geometry is built once. Moving obstacles are kinematic (mass 0) bodies placed on their
waypoint path every physics step, so robots collide with them as with a wall that moves.
"""

from __future__ import annotations

from dataclasses import dataclass

from lfbullet.sim.paths import WaypointPath
from lfbullet.sim.plan import wall_specs
from lfbullet.sim.pybullet_quiet import pb
from lfbullet.world.spec import ObstacleSpec, WorldSpec

_GREY = (0.55, 0.55, 0.6, 1.0)
_WALL = (0.35, 0.35, 0.38, 1.0)
_MOVING = (0.18, 0.18, 0.2, 1.0)  # near black, as in lfbullet.render.style.MOVING


@dataclass
class MovingBody:
    body_id: int
    path: WaypointPath
    z: float
    orientation: tuple[float, float, float, float]
    index: int  # index into WorldSpec.obstacles


def _shape(client: int, obstacle: ObstacleSpec, rgba: tuple[float, ...]) -> tuple[int, int]:
    half_h = 0.5 * obstacle.height
    if obstacle.shape == "box":
        assert obstacle.size is not None
        half = [0.5 * obstacle.size[0], 0.5 * obstacle.size[1], half_h]
        col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
        vis = pb.createVisualShape(
            pb.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=client
        )
    else:
        assert obstacle.radius is not None
        col = pb.createCollisionShape(
            pb.GEOM_CYLINDER, radius=obstacle.radius, height=obstacle.height, physicsClientId=client
        )
        vis = pb.createVisualShape(
            pb.GEOM_CYLINDER,
            radius=obstacle.radius,
            length=obstacle.height,
            rgbaColor=rgba,
            physicsClientId=client,
        )
    return col, vis


def _place(client: int, col: int, vis: int, x: float, y: float, z: float, yaw: float) -> int:
    return pb.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=col,
        baseVisualShapeIndex=vis,
        basePosition=[x, y, z],
        baseOrientation=pb.getQuaternionFromEuler([0.0, 0.0, yaw]),
        physicsClientId=client,
    )


def build_floor(client: int, world: WorldSpec) -> int:
    """A thin static box under the whole arena; its top face is z = 0."""
    w, h = world.arena.size
    half = [0.5 * w + 0.5, 0.5 * h + 0.5, 0.01]
    col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
    vis = pb.createVisualShape(
        pb.GEOM_BOX, halfExtents=half, rgbaColor=(0.92, 0.92, 0.9, 1), physicsClientId=client
    )
    floor = _place(client, col, vis, 0.0, 0.0, -0.01, 0.0)
    pb.changeDynamics(floor, -1, lateralFriction=1.0, physicsClientId=client)
    return floor


def build_walls(client: int, world: WorldSpec) -> list[int]:
    """Wall bodies for :func:`wall_specs`."""
    walls = []
    for spec in wall_specs(world):
        assert spec.center is not None
        col, vis = _shape(client, spec, _WALL)
        walls.append(_place(client, col, vis, *spec.center, 0.5 * spec.height, 0.0))
    return walls


def build_obstacles(client: int, world: WorldSpec) -> tuple[list[int], list[MovingBody]]:
    """Static obstacle bodies and moving obstacle bodies (placed at their t = 0 position)."""
    static: list[int] = []
    moving: list[MovingBody] = []
    for index, obstacle in enumerate(world.obstacles):
        z = 0.5 * obstacle.height
        if obstacle.motion is None:
            assert obstacle.center is not None
            col, vis = _shape(client, obstacle, _GREY)
            static.append(_place(client, col, vis, *obstacle.center, z, obstacle.yaw))
        else:
            path = WaypointPath(obstacle.motion)
            col, vis = _shape(client, obstacle, _MOVING)
            body = _place(client, col, vis, *path.position(0.0), z, obstacle.yaw)
            orientation = tuple(pb.getQuaternionFromEuler([0.0, 0.0, obstacle.yaw]))
            moving.append(
                MovingBody(body_id=body, path=path, z=z, orientation=orientation, index=index)
            )
    return static, moving


def move_obstacles(client: int, moving: list[MovingBody], t: float) -> None:
    """Place every moving obstacle where its path puts it at sim time ``t``."""
    for body in moving:
        x, y = body.path.position(t)
        pb.resetBasePositionAndOrientation(
            body.body_id,
            [x, y, body.z],
            body.orientation,
            physicsClientId=client,
        )

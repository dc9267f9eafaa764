"""The route planner's world-file parameters (agents.<role>: the route_planner stack's planner keys,
docs/world_format.md): swarm variant, cost mode, swarm size and budget, fitness weights, failure
rule, and the parameters of each cost mode."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from lfbullet.core.schema import spec_field
from lfbullet.planning.global_route import (
    GlobalRouteParams,
)
from lfbullet.planning.grid import GridParams
from lfbullet.planning.scan_cost import ScanCostParams

PlannerName = Literal["opso", "gpso", "gpso_inertia", "dpso"]


CostName = Literal["geodesic", "paper", "global"]


@dataclass(frozen=True)
class RouteParams:
    planner: PlannerName = spec_field(
        "dpso",
        doc="swarm variant: opso, gpso (Krohling), gpso_inertia (Gaussian with inertia) or dpso",
    )
    cost: CostName = spec_field(
        "geodesic",
        doc="waypoint cost: geodesic (obstacle memory, cost-to-goal), paper (distance to the"
        " goal plus a penalty from the latest scan, no memory: Tutuko et al. 2019's experiment"
        " read as a per-step search) or global (each particle a whole route of via-points over"
        " the map, planned in events of up to global_route.iterations iterations)",
    )
    particles: int = spec_field(30, doc="swarm size", ge=2, le=10_000)
    iterations_per_tick: int = spec_field(
        5, doc="swarm iterations run every control tick", ge=1, le=10_000
    )
    schedule_iterations: int = spec_field(
        1000,
        doc="T of the variant's schedule (DPSO's w and c1, c2 run over T iterations)",
        ge=1,
        le=10_000_000,
    )
    step_radius_m: float = spec_field(
        0.15, doc="waypoints lie within this distance", unit="m", gt=0.0
    )
    w_progress: float = spec_field(1.0, doc="weight of progress (geodesic cost-to-goal)", ge=0.0)
    w_block: float = spec_field(
        1.0, doc="cost of each blocked sample on the way to a waypoint", ge=0.0
    )
    w_turn: float = spec_field(0.3, doc="weight of the turn needed to face the waypoint", ge=0.0)
    w_smooth: float = spec_field(0.2, doc="weight of the change of waypoint direction", ge=0.0)
    progress_m: float = spec_field(
        0.05, doc="cost-to-goal decrease that counts as progress", unit="m", ge=0.0
    )
    stall_s: float = spec_field(
        40.0, doc="report failure after this long without progress", unit="s", gt=0.0
    )
    stuck_m: float = spec_field(
        0.1, doc="report failure after stall_s within this distance of one point", unit="m", ge=0.0
    )
    grid: GridParams = spec_field(
        factory=GridParams, doc="obstacle memory (cost: geodesic and global)"
    )
    paper: ScanCostParams = spec_field(
        factory=ScanCostParams, doc="per-step fitness of cost: paper"
    )
    global_route: GlobalRouteParams = spec_field(
        factory=GlobalRouteParams, doc="whole-route fitness and planning events of cost: global"
    )
    map_known: bool = spec_field(
        False, doc="start with the world's static obstacles and walls in the obstacle memory"
    )

"""The tuning-throughput suite's CPU-time figure: the share of the speed-up its cores allow
(the targets table's tuning row, measurable on a shared machine where the wall speed-up is
the load's)."""

from __future__ import annotations

import pytest

from lfbullet.bench.tuning import Timing, cpu_efficiency


def _timing(wall: float, cpu: float | None, evaluations: int = 40) -> Timing:
    return Timing(wall, cpu, evaluations, evaluations // 4, {})


def test_the_share_is_the_speed_up_over_the_speed_up_the_cores_allow():
    serial = _timing(20.0, 10.0)  # 0.5 cores
    pool = _timing(8.0, 12.0)  # 1.5 cores: 3x serial's cores, 2.5x its speed
    speed_up = (40 / 8.0) / (40 / 20.0)
    cores = (12.0 / 8.0) / (10.0 / 20.0)
    assert cpu_efficiency(serial, pool) == pytest.approx(speed_up / cores)
    assert cpu_efficiency(serial, pool) == pytest.approx(10.0 / 12.0)
    assert cpu_efficiency(serial, serial) == pytest.approx(1.0)


def test_a_run_without_its_cpu_time_is_refused():
    with pytest.raises(ValueError, match="CPU time"):
        cpu_efficiency(_timing(20.0, 10.0), _timing(8.0, None))

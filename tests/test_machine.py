"""The machine factor of the cost model: a real YADE probe, its cache per boot, the override."""

import json
import os

import pytest

from orchestrator import cost as costs
from orchestrator import machine


@pytest.fixture
def fresh(monkeypatch, tmp_path):
    """No override, no memory of an earlier answer, the cache in a temporary folder."""
    monkeypatch.delenv(machine.FACTOR_ENV, raising=False)
    monkeypatch.setattr(machine, "_answer", {})
    return str(tmp_path / "cache" / "machine-speed.json")


def test_the_probe_runs_in_yade_and_is_kept_for_the_boot(fresh, monkeypatch):
    factor, how = machine.speed_factor(cache_file=fresh)
    assert factor > 0 and "speed_probe.py" in how, how
    with open(fresh) as f:
        kept = json.load(f)
    assert kept["boot_id"] == machine.boot_id() and kept["grains"] == 400 and kept["interactions"] > 300
    assert kept["particle_steps_per_second"] == pytest.approx(factor * machine.REFERENCE_PROBE_SPEED)
    # the same boot: the kept answer, no second probe (a probe would fail with this YADE)
    monkeypatch.setattr(machine, "_answer", {})
    assert machine.speed_factor(yade="/nonexistent/yade", cache_file=fresh)[0] == factor
    # another boot: probed again; a YADE that cannot run gives the reference's speed and says why
    kept["boot_id"] = "another boot"
    with open(fresh, "w") as f:
        json.dump(kept, f)
    monkeypatch.setattr(machine, "_answer", {})
    factor2, how2 = machine.speed_factor(yade="/nonexistent/yade", cache_file=fresh)
    assert factor2 == 1.0 and "not measured" in how2


def test_the_factor_scales_every_cost_and_the_environment_sets_it(monkeypatch):
    from orchestrator.records import make_record
    params = make_record({}).params
    monkeypatch.setenv(machine.FACTOR_ENV, "1")
    one = (costs.run_cost(params) - costs.STARTUP, costs.settle_cost(params), costs.deposit_cost(params))
    monkeypatch.setenv(machine.FACTOR_ENV, "2.5")
    assert machine.speed_factor() == (2.5, "set by %s" % machine.FACTOR_ENV)
    faster = (costs.run_cost(params) - costs.STARTUP, costs.settle_cost(params), costs.deposit_cost(params))
    assert faster == pytest.approx([x / 2.5 for x in one])
    monkeypatch.setenv(machine.FACTOR_ENV, "fast")
    from results_schema.errors import BadInput
    with pytest.raises(BadInput, match=machine.FACTOR_ENV):
        machine.speed_factor()

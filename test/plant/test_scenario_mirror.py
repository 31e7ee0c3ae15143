"""sim_plant.scenario: the fields are the one mirror of a run (parameters, provenance, --set).

A new :class:`Scenario` field is one edit (the field and its metadata, plus its docs): the
plant_node parameters (:meth:`Scenario.to_params`, :func:`plant_param_specs`), their reading
back (:meth:`Scenario.from_params`) and a bag's provenance are derived from the fields. The
truth here is the dataclass itself: every field, set away from its default in one of the
samples below, comes back equal through each mirror (the samples must cover every field, so
a field added without a way through fails here). test/ros/test_plant_node.py checks that
the node declares exactly these parameters through its real parameter services.
"""

from dataclasses import fields, replace
import json
import os

import pytest

from damper_control.core.paths import config_path
from sim_plant import scenario as sc
from sim_plant.models import load_plant
from sim_plant.scenario import Scenario, ScenarioError


def _samples():
    route = str(config_path('routes', 'mixed_drive.yaml'))
    return (
        Scenario(model='truck', strategy='passive', passive_c=1200.0, road='sweep',
                 speed_kmh=80.0, duration=3.0, seed=7, dt=0.002, sweep_amplitude=0.02,
                 sweep_f_start=1.5, sweep_f_end=12.0,
                 plant_overrides=(('truck.sprung_mass', 3.5e3), ('damper.c_min', 1.0)),
                 plant_config=os.path.abspath('config/truck_vehicle.yaml'),
                 allow_implausible=True),
        Scenario(strategy='curve', curve=os.path.abspath('config/curves/quarter_car_C.yaml'),
                 route=route, seed=2 ** 31 - 1),
        Scenario(strategy='skyhook', road_grade='B', speed_kmh=0.1, duration=0.01, seed=0,
                 dt=1.0e-5, faults=('dropout@0.001+0.002',)),
        Scenario(strategy='clipped_lq', lq_file=str(config_path(
            'limit', 'quarter_car_clipped_lq_D.yaml'))),
    )


def _controller_fields(scn):
    return {f.name: getattr(scn, f.name) for f in fields(Scenario)
            if f.metadata['node'] == sc.CONTROLLER}


def test_the_samples_set_every_field_away_from_its_default():
    default = Scenario()
    unset = {f.name for f in fields(Scenario)
             if all(getattr(s, f.name) == getattr(default, f.name) for s in _samples())}
    assert not unset, f'no sample sets {sorted(unset)}: add one to _samples()'


def test_every_field_says_which_node_takes_it():
    for f in fields(Scenario):
        assert f.metadata['node'] in (sc.PLANT, sc.CONTROLLER), f.name
        if f.metadata['node'] == sc.PLANT:
            assert f.metadata['doc'], f'{f.name}: a plant_node parameter needs its description'
    # The controller's fields reach controller_node through strategy_law (mode, passive_c,
    # curve), never as plant_node parameters.
    assert set(_controller_fields(Scenario())) == {'strategy', 'passive_c', 'curve', 'lq_file'}


@pytest.mark.parametrize('index', range(4))
def test_to_params_and_from_params_round_trip_every_field(index):
    scn = _samples()[index]
    params = scn.to_params()
    assert list(params) == [f.name for f in sc.plant_fields()]
    back = Scenario.from_params(params, **_controller_fields(scn))
    assert back == scn
    for f in fields(Scenario):
        assert getattr(back, f.name) == getattr(scn, f.name), f.name


def test_the_parameters_have_the_types_a_parameter_file_keeps():
    # What yaml.safe_dump and rclpy take: no None, no tuple, floats where the ranges are
    # real-valued (an int would be the wrong type for a double parameter).
    for scn in _samples() + (Scenario(),):
        for name, value in scn.to_params().items():
            assert value is not None and not isinstance(value, tuple), name
            rng = sc.RANGES.get(name)
            if rng is not None:
                assert type(value) is (int if rng.integer else float), name
    params = Scenario().to_params()
    assert params['dt'] == 0.0 and params['route'] == params['plant_config'] == ''
    assert params['plant_overrides'] == ['']  # an empty list has no type in a file
    assert Scenario.from_params(params) == Scenario()


def test_file_names_travel_absolute():
    scn = Scenario(plant_config='config/quarter_car_vehicle.yaml')
    params = scn.to_params()
    assert params['plant_config'] == os.path.abspath('config/quarter_car_vehicle.yaml')
    assert Scenario.from_params(params) == replace(scn, plant_config=params['plant_config'])


def test_plant_param_specs_carry_the_ranges_and_the_defaults():
    specs = {name: (default, doc, opts) for name, default, doc, opts in sc.plant_param_specs()}
    assert list(specs) == [f.name for f in sc.plant_fields()]
    assert {k: v[0] for k, v in specs.items()} == Scenario().to_params()
    for name, rng in sc.RANGES.items():
        if name not in specs:
            continue
        opts = specs[name][2]
        lo = 0.0 if name == 'dt' else rng.lo  # dt 0: the model's own step
        assert (opts['lo'], opts['hi']) == (lo, rng.hi), name
        # The descriptor's range holds the default (rclpy refuses a default outside it).
        assert opts['lo'] <= specs[name][0] <= opts['hi'], name
    assert specs['road'][2]['constraints'] == 'iso or sweep'


def test_overrides_are_parsed_once_for_the_cli_and_the_node():
    assert sc.parse_overrides(['quarter_car.sprung_mass=351.5', ' damper.c_min = 2 ']) == (
        ('quarter_car.sprung_mass', 351.5), ('damper.c_min', 2.0))
    for bad, says in (('quarter_car.sprung_mass', 'is not SECTION.NAME=NUMBER'),
                      ('=3', 'is not SECTION.NAME=NUMBER'), ('a.b=x', 'is not a number')):
        with pytest.raises(ScenarioError, match=says) as err:
            sc.parse_overrides([bad])
        assert err.value.field == 'plant_overrides'
    pairs = (('quarter_car.sprung_mass', 0.1 + 0.2), ('damper.c_min', 1e-300))
    assert sc.parse_overrides(sc.format_overrides(pairs)) == pairs  # bit for bit
    params = dict(Scenario().to_params(), plant_overrides=['a.b=x'])
    with pytest.raises(ScenarioError, match='is not a number'):
        Scenario.from_params(params)


@pytest.mark.parametrize('index', range(4))
def test_the_provenance_gives_the_scenario_back(index):
    scn = _samples()[index]
    plant = load_plant(scn.model)[0]
    custom = sc.provenance(scn, {'mode': scn.strategy}, plant, 'inproc')
    assert sc.scenario_from_provenance(custom) == scn
    assert json.loads(custom['damper_control.scenario'])['seed'] == scn.seed


def test_a_field_marked_provenance_if_set_is_left_out_unset():
    plant = load_plant('quarter_car')[0]
    kept = json.loads(sc.provenance(Scenario(), {}, plant, 'inproc')[
        'damper_control.scenario'])
    marked = {f.name for f in fields(Scenario) if f.metadata['provenance_if_set']}
    assert marked == {'plant_config', 'allow_implausible', 'faults', 'lq_file'}
    assert set(kept) == {f.name for f in fields(Scenario)} - marked
    assert sc.scenario_from_provenance({}) is None

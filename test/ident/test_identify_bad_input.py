"""identify_damper on bad input: one line naming the file and column or row, nothing written.

Small campaigns of the virtual dyno, edited into each fault; exit code 1.
"""

import numpy as np
import pytest

from damper_control.cli import identify_damper
from damper_control.core.damper_map import load_map
from damper_control.core.paths import config_path
from sim_plant import dyno

PROTO = dyno.Protocol(currents=(0.0, 0.3, 1.6), peak_velocities=(0.02, 0.05, 0.1, 0.3, 0.6),
                      cycles=3, gas_velocities=(0.01, 0.02), step_velocities=(0.2,))


@pytest.fixture(scope='module')
def campaign():
    mp = load_map(config_path('dampers', 'quarter_car_cdc.yaml'))
    damper = dyno.DynoDamper(dyno.Characteristic(mp))
    return damper, dyno.run_campaign(damper, PROTO, np.random.default_rng(3))


def _run(tmp_path, capsys, char_text, gas_text=None, extra=()):
    (tmp_path / 'char.csv').write_text(char_text)
    argv = ['--characteristic', str(tmp_path / 'char.csv'), '--out', str(tmp_path / 'o.yaml')]
    if gas_text is not None:
        (tmp_path / 'gas.csv').write_text(gas_text)
        argv += ['--gas', str(tmp_path / 'gas.csv')]
    code = identify_damper.main(argv + list(extra))
    err = capsys.readouterr().err.strip()
    return code, err


def _edit(rec, **channels):
    return dyno.record_csv(dyno.DynoRecord(**dict(rec.__dict__, **channels)))


def test_good_campaign_is_written(campaign, tmp_path, capsys):
    _, recs = campaign
    code, err = _run(tmp_path, capsys, dyno.record_csv(recs['characteristic']),
                     dyno.record_csv(recs['gas']))
    assert code == 0, err
    assert load_map(tmp_path / 'o.yaml').currents.tolist() == [0.3, 1.6]


def _faults(recs):
    rec = recs['characteristic']
    n = rec.time.size
    text = dyno.record_csv(rec)
    t_back = rec.time.copy()
    t_back[500] = t_back[498]
    f_nan = rec.force.copy()
    f_nan[1000:1010] = np.nan
    one_level = np.where(rec.current_command > 0, 0.3, 0.0)
    no_effect = rec.force.copy()
    hi = rec.current_command > 1
    # A "current" that changes nothing: the 1.6 A tests carry the 0.3 A tests' forces.
    lo_f = rec.force[(rec.current_command > 0) & ~hi]
    no_effect[hi] = lo_f[:hi.sum()] if lo_f.size >= hi.sum() else no_effect[hi]
    noise = np.random.default_rng(0).standard_normal(n) * 1e-3
    falling = rec.force.copy()
    # Compression and rebound forces of the 0.3 A tests halve above 0.2 m/s.
    a = (np.abs(rec.velocity) > 0.2) & (rec.current_command > 0) & ~hi
    falling[a] *= 0.5
    return {
        'missing column': (text.replace('force', 'load', 1), "column 'force'"),
        'kN declared as N': (_edit(rec, force=rec.force / 1e3), 'is the unit right'),
        'time not increasing': (_edit(rec, time=t_back), 'row 502'),
        'NaN run': (_edit(rec, force=f_nan), 'rows 1002-1011'),
        'single current': (_edit(rec, current_command=one_level), 'a single current level'),
        'no current effect': (_edit(rec, force=no_effect), 'do not change the force'),
        'displacement is noise': (_edit(rec, displacement=noise), 'looks like noise'),
        'non-monotone data': (_edit(rec, force=falling), 'not increasing in velocity'),
    }


@pytest.mark.parametrize('fault', ['missing column', 'kN declared as N', 'time not increasing',
                                   'NaN run', 'single current', 'no current effect',
                                   'displacement is noise', 'non-monotone data'])
def test_bad_input_is_one_line_naming_the_place_and_writes_nothing(
        campaign, tmp_path, capsys, fault):
    _, recs = campaign
    text, expected = _faults(recs)[fault]
    code, err = _run(tmp_path, capsys, text, dyno.record_csv(recs['gas']))
    assert code == 1, err
    assert len(err.splitlines()) == 1, err
    assert expected in err and 'char.csv' in err, err
    assert not (tmp_path / 'o.yaml').exists()


def test_too_few_velocity_levels(campaign, tmp_path, capsys):
    few = dyno.Protocol(currents=(0.0, 0.3, 1.6), peak_velocities=(0.05, 0.3, 0.6), cycles=3)
    rec = dyno.characteristic_test(campaign[0], few, np.random.default_rng(1))
    code, err = _run(tmp_path, capsys, dyno.record_csv(rec))
    assert code == 1 and 'velocity levels' in err and 'need at least 4' in err, err
    assert 'char.csv' in err and not (tmp_path / 'o.yaml').exists()


def test_unknown_unit_and_role_are_usage_of_the_columns(campaign, tmp_path, capsys):
    _, recs = campaign
    code, err = _run(tmp_path, capsys, dyno.record_csv(recs['characteristic']), None,
                     ['--unit', 'force=lbf'])
    assert code == 1 and "'lbf' is not one of" in err, err
    code, err = _run(tmp_path, capsys, dyno.record_csv(recs['characteristic']), None,
                     ['--column', 'pressure=p'])
    assert code == 1 and "unknown name roles ['pressure']" in err, err
    assert not (tmp_path / 'o.yaml').exists()


def test_cli_writes_map_and_plant_configuration_the_plant_loads(campaign, tmp_path, capsys):
    from sim_plant.models import load_plant
    _, recs = campaign
    paths = dyno.write_records(recs, tmp_path / 'dyno')
    out, plant = tmp_path / 'qc_id.yaml', tmp_path / 'qc_id_vehicle.yaml'
    code = identify_damper.main(['--characteristic', paths['characteristic'], '--gas',
                                 paths['gas'], '--steps', paths['steps'], '--out', str(out),
                                 '--plant-out', str(plant)])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert 'valve: time constant' in captured.out
    p, _ = load_plant('quarter_car', path=plant)
    hw = p.hardware
    assert hw.map_file == str(out) and hw.damper_map.name == 'qc_id'
    # Three steps and a two-row map here (the round trips test the accuracy): the values
    # are the file's.
    text = out.read_text()
    assert f'time_constant_s: {hw.valve.valve_time_constant:g}' in text
    assert f'command_delay_samples: {hw.valve.command_delay}' in text
    assert hw.ride_height.bits == 12  # the base vehicle configuration's sensors stay


def test_the_column_template_of_the_docs_reads(tmp_path):
    from pathlib import Path
    from damper_control.ident.dynofile import spec_from_yaml
    doc = (Path(__file__).resolve().parents[2] / 'docs' / 'damper.md').read_text()
    block = doc.split('```yaml\ncolumns:', 1)[1].split('```', 1)[0]
    (tmp_path / 'cols.yaml').write_text('columns:' + block)
    spec = spec_from_yaml(tmp_path / 'cols.yaml')
    assert spec.column('force') == 'Load' and spec.unit('force') == 'kN'
    assert spec.unit('time') == 'ms' and spec.motion == 'displacement'


def test_a_velocity_channel_in_place_of_displacement(campaign, tmp_path, capsys):
    _, recs = campaign

    def as_velocity(rec):  # the same file with the velocity in the motion column
        text = dyno.record_csv(dyno.DynoRecord(**dict(rec.__dict__, displacement=rec.velocity)))
        return text.replace('displacement', 'vel', 1)
    code, err = _run(tmp_path, capsys, as_velocity(recs['characteristic']),
                     as_velocity(recs['gas']), ['--velocity-channel', '--column', 'velocity=vel'])
    assert code == 0, err
    assert load_map(tmp_path / 'o.yaml').currents.tolist() == [0.3, 1.6]


def test_a_poor_fit_is_written_warned_and_marked(campaign, tmp_path, capsys):
    _, recs = campaign
    code, err = _run(tmp_path, capsys, dyno.record_csv(recs['characteristic']),
                     dyno.record_csv(recs['gas']), ['--poor-fit-percent', '0.1'])
    assert code == 0, err
    assert 'warning: poor fit at' in err
    text = (tmp_path / 'o.yaml').read_text()
    assert 'quality: poor' in text and 'WARNING' in text.splitlines()[1]
    load_map(tmp_path / 'o.yaml')  # still a valid map


def test_out_in_a_missing_directory_is_usage_before_any_work(campaign, tmp_path, capsys):
    _, recs = campaign
    (tmp_path / 'char.csv').write_text(dyno.record_csv(recs['characteristic']))
    code = identify_damper.main(['--characteristic', str(tmp_path / 'char.csv'), '--out',
                                 str(tmp_path / 'no' / 'o.yaml')])
    assert code == 2 and 'no such directory' in capsys.readouterr().err

"""The shipped response tables (config/road_response) are the models' own."""

import shutil

import pytest

from damper_control.core.paths import config_dir
from damper_control.core.road_schedule import load_response_table, same_table
from damper_control.tools import road_response


@pytest.mark.parametrize('model', ['quarter_car', 'truck'])
def test_the_shipped_table_is_the_model_table(model):
    # Computed here, shipped from another machine: road_schedule.SAME_RTOL (1e-9) says why.
    assert road_response.up_to_date(model)


def test_check_exits_1_on_a_stale_file(tmp_path, monkeypatch, capsys):
    shutil.copytree(config_dir(), tmp_path / 'config')
    monkeypatch.setenv('DAMPER_CONTROL_CONFIG', str(tmp_path / 'config'))
    f = tmp_path / 'config' / 'road_response' / 'quarter_car.yaml'
    f.write_text(f.read_text().replace('c: [500.0,', 'c: [501.0,', 1))
    assert road_response.main(['--check', '--model', 'quarter_car']) == 1
    assert 'differs' in capsys.readouterr().out


def test_a_payload_table_is_the_heavier_plant_an_implausible_one_refused(tmp_path, capsys):
    out = tmp_path / 'heavy.yaml'
    assert road_response.main(['--model', 'quarter_car', '--set',
                               'quarter_car.sprung_mass=480', '--out', str(out)]) == 0
    heavy = load_response_table('quarter_car', out)
    assert same_table(heavy, road_response.model_table(
        'quarter_car', (('quarter_car.sprung_mass', 480.0),)))
    assert not same_table(heavy, load_response_table('quarter_car'))
    assert 'sprung_mass: 480.0' in out.read_text()
    assert road_response.main(['--model', 'quarter_car', '--set',
                               'quarter_car.sprung_mass=1200', '--out', str(out)]) == 2
    err = capsys.readouterr().err
    assert 'sprung_mass: 1200 kg is 3.00 x quarter_car (400 kg), outside' in err
    assert same_table(load_response_table('quarter_car', out), heavy)  # not touched

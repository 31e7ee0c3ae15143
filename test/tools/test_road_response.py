"""The shipped response tables (config/road_response) are the models' own."""

import shutil

import pytest

from damper_control.core.paths import config_dir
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

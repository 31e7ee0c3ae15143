"""canlog: exit codes and one-line errors; nothing written on bad input."""

from pathlib import Path

import can
import yaml

from damper_control.cli import canlog

ROOT = Path(__file__).resolve().parents[2]
FD_MAP = ROOT / 'config' / 'can' / 'damper_fd.yaml'


def _run(argv, capsys):
    code = canlog.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_check_prints_the_schedule(capsys):
    code, out, err = _run(['check', FD_MAP], capsys)
    assert code == 0 and err == ''
    assert '500 Hz, bus load 32.1 %' in out and 'Sensors' in out and 'R   614.0 us' in out


def test_bad_maps_exit_1_in_one_line(capsys, tmp_path):
    code, out, err = _run(['check', FD_MAP, '--rate', '1000'], capsys)
    assert code == 1 and out == '' and err.count('\n') == 1
    assert 'over the limit of 50 %' in err
    doc = yaml.safe_load(FD_MAP.read_text())
    doc['dbc'] = str(FD_MAP.parent / 'damper_fd.dbc')
    doc['corners']['RL']['current'] = 'Setpoints.Current_XX'
    (tmp_path / 'm.yaml').write_text(yaml.safe_dump(doc))
    code, _, err = _run(['check', tmp_path / 'm.yaml'], capsys)
    assert code == 1 and err.count('\n') == 1
    assert "corners.RL.current: signal 'Current_XX' is not in message 'Setpoints'" in err


def test_to_bag_bad_input_writes_nothing(capsys, tmp_path):
    code, _, err = _run(['to-bag', tmp_path / 'x.mdf', '--map', FD_MAP, '--out',
                         tmp_path / 'bag'], capsys)
    assert code == 1 and 'unknown CAN log format' in err and err.count('\n') == 1
    with can.Logger(str(tmp_path / 'other.log')) as w:
        w.on_message_received(can.Message(timestamp=1.0, arbitration_id=0x7ff, data=b'\0'))
    code, _, err = _run(['to-bag', tmp_path / 'other.log', '--map', FD_MAP, '--out',
                         tmp_path / 'bag'], capsys)
    assert code == 1 and 'no sample' in err
    assert not (tmp_path / 'bag').exists()


def test_usage_errors_exit_2(capsys):
    code, _, err = _run(['to-bag'], capsys)
    assert code == 2 and 'usage' in err


def test_budget_prints_the_docs_table(capsys):
    code, out, _ = _run(['budget'], capsys)
    assert code == 0
    assert out in (ROOT / 'docs' / 'can.md').read_text()

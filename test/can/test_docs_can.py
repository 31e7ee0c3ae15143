"""docs/can.md's timing table is the code's: ``canlog budget`` prints the same rows."""

from pathlib import Path

from damper_control.can import budget

ROOT = Path(__file__).resolve().parents[2]


def test_the_docs_table_is_the_analysis():
    text = (ROOT / 'docs' / 'can.md').read_text()
    start = text.index('<!-- can-budget -->\n') + len('<!-- can-budget -->\n')
    end = text.index('<!-- /can-budget -->')
    table = budget.markdown_table(budget.shipped_rows(str(ROOT / 'config')))
    assert text[start:end] == table


def test_the_budget_rows_by_hand():
    rows = budget.shipped_rows(str(ROOT / 'config'))
    fd, classic = rows[0][1], rows[1][1]
    b = budget.budget(fd, 500)
    # 500 Hz: Setpoints 205.5 us, Sensors 245.5 us, EcuStatus 163 us every 2 ms, speed 123 us
    # every 10 ms, status 123 us every 100 ms
    assert abs(b.load - (205.5 + 245.5 + 163.0) / 2000 - 123 / 10000 - 123 / 100000) < 1e-12
    # the sensor frame: blocked by the longest lower frame (EcuStatus, 163 us), after the
    # setpoint frame, then its own 245.5 us
    assert abs(b.r_sensor - (163.0 + 205.5 + 245.5) * 1e-6) < 1e-12
    assert b.command_delay == 1 and budget.budget(fd, 1000).command_delay == 2
    # classic 1 kHz: 11 frames of 270 us per ms, 300 %: unschedulable
    assert not budget.budget(classic, 1000).schedulable


def test_the_docs_split_table_is_the_analysis():
    from damper_control.can import contract, curve_link
    from damper_control.core import curves
    text = (ROOT / 'docs' / 'can.md').read_text()
    start = text.index('<!-- can-split-budget -->\n') + len('<!-- can-split-budget -->\n')
    end = text.index('<!-- /can-split-budget -->')
    c = contract.load(ROOT / 'config' / 'can' / 'damper_split.yaml')
    curve, _ = curves.load_curve(ROOT / 'config' / 'curves' / 'quarter_car_D.yaml')
    assert text[start:end] == budget.split_markdown(c, len(curve_link.segments(curve, 1)))

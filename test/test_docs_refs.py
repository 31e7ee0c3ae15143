"""What the docs and docstrings point at exists, and every controller parameter is documented.

- Every ``controller_node`` parameter (the declaration table ``PARAMETERS`` of
  ``damper_control/core/control_params.py`` and every key of config/controller.yaml, groups
  dotted) has a row in the parameter table of docs/nodes.md, and every row of that table
  names a parameter.
- Every ``:mod:`` / ``:func:`` / ``:class:`` / ``:meth:`` / ``:attr:`` / ``:data:`` /
  ``:exc:`` target in the package, sim_plant and bench resolves: an importable dotted path,
  a name of the module it is written in, or an attribute of one of that module's classes
  (class attributes, dataclass fields and ``self.<name>`` assignments).
- Every ``test/...py`` path named in a source file or a doc page is a file.
"""

import builtins
import importlib
import inspect
from pathlib import Path
import re

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / 'README.md'] + sorted((ROOT / 'docs').glob('*.md'))
SOURCES = sorted(p for d in ('damper_control', 'sim_plant', 'bench')
                 for p in (ROOT / d).rglob('*.py'))
ROLE = re.compile(r':(mod|func|class|meth|attr|data|exc|obj):`([^`]+)`')
TEST_PATH = re.compile(r'(?<![\w/.])(test/[\w/]+\.py)')
PARAM_SECTION = '## controller_node parameters'
ROW = re.compile(r'^\|\s*`([a-z_][a-z0-9_.]*)`\s*\|', re.M)


# --------------------------------------------------------------- controller parameters

def _declared():
    """Names of the controller's declaration table (first item of each PARAMETERS entry)."""
    from damper_control.core.control_params import PARAMETERS
    return {entry[0] for entry in PARAMETERS}


def _yaml_keys(mapping, prefix=''):
    out = set()
    for key, value in mapping.items():
        if isinstance(value, dict):
            out |= _yaml_keys(value, f'{prefix}{key}.')
        else:
            out.add(f'{prefix}{key}')
    return out


def _controller_parameters():
    doc = yaml.safe_load((ROOT / 'config' / 'controller.yaml').read_text())
    return _declared() | _yaml_keys(doc['controller_node']['ros__parameters'])


def _table_rows(text):
    """Parameter names of the rows of the PARAM_SECTION table of a page."""
    if PARAM_SECTION not in text:
        return set()
    section = text.split(PARAM_SECTION, 1)[1].split('\n## ', 1)[0]
    return set(ROW.findall(section))


def test_every_controller_parameter_has_a_row_in_docs_nodes():
    params = _controller_parameters()
    assert {'mode', 'curve.form', 'rt_cpus', 'road_schedule.block_s'} <= params, params
    rows = _table_rows((ROOT / 'docs' / 'nodes.md').read_text())
    assert not params - rows, f'undocumented in docs/nodes.md: {sorted(params - rows)}'
    assert not rows - params, f'docs/nodes.md documents no such parameter: {sorted(rows - params)}'


def test_a_missing_row_is_caught():
    text = f'{PARAM_SECTION}\n\n| name | unit |\n|---|---|\n| `mode` | - |\n\n## next\n| `x` |'
    assert _table_rows(text) == {'mode'}


# --------------------------------------------------------------- cross references

def _module_of(path):
    parts = list(path.relative_to(ROOT).with_suffix('').parts)
    if parts[-1] == '__init__':
        parts = parts[:-1]
    return '.'.join(parts)


def _getattrs(obj, names):
    for name in names:
        obj = getattr(obj, name)
    return obj


def _instance_attribute(cls, name):
    if name in getattr(cls, '__dataclass_fields__', {}) or name in getattr(cls, '__slots__', ()):
        return True
    try:
        src = inspect.getsource(cls)
    except (OSError, TypeError):
        return False
    return re.search(rf'self\.{re.escape(name)}\s*(:|=[^=])', src) is not None


def resolves(target, module):
    """Whether a role target names something: dotted path, module name or class member."""
    if target.endswith('>') and ' <' in target:  # an explicit title: ``title <target>``
        target = target[target.rindex(' <') + 2:-1]
    if any(c.isspace() for c in target):
        return False  # a target broken over lines or padded: no tool reads it
    parts = target.lstrip('~.').removesuffix('()').split('.')
    for i in range(len(parts), 0, -1):  # an importable prefix, then attributes
        try:
            obj = importlib.import_module('.'.join(parts[:i]))
        except ImportError:
            continue
        try:
            _getattrs(obj, parts[i:])
            return True
        except AttributeError:
            if i == len(parts) - 1 and isinstance(obj, type):
                return _instance_attribute(obj, parts[-1])
            break
    for scope in (module, builtins):
        try:
            obj = _getattrs(scope, parts[:-1])
        except AttributeError:
            continue
        if hasattr(obj, parts[-1]) or (isinstance(obj, type)
                                       and _instance_attribute(obj, parts[-1])):
            return True
    if len(parts) == 1:  # a member of one of the module's own classes
        return any(isinstance(v, type) and v.__module__ == module.__name__
                   and (hasattr(v, parts[0]) or _instance_attribute(v, parts[0]))
                   for v in vars(module).values())
    return False


def _role_targets():
    out = []
    for path in SOURCES:
        for role, target in ROLE.findall(path.read_text()):
            out.append((str(path.relative_to(ROOT)), role, target))
    return out


@pytest.mark.parametrize('path, role, target', _role_targets())
def test_role_target_resolves(path, role, target):
    module = importlib.import_module(_module_of(ROOT / path))
    assert resolves(target, module), f'{path}: :{role}:`{target}` names nothing'


@pytest.mark.parametrize('target', ['damper_control.scenario.build_road', 'pso.minimize',
                                    'damper_control.tools.inproc.\nrun_stepwise',
                                    'CurveSet.no_such_member', 'no_such_name',
                                    'title <damper_control.core.no_such_module>'])
def test_a_dangling_target_is_caught(target):
    from damper_control.core import curve_set
    assert not resolves(target, curve_set)


def test_targets_of_each_kind_resolve():
    from damper_control.core import curve_set, road_estimate
    for target in ('damper_control.core.laws.commands', '~damper_control.core.curves',
                   'CurveSet.blended_packed', 'CurveSet.default_speed_kmh', 'open',
                   'a title <damper_control.core.curve_set.CurveSet.single>'):
        assert resolves(target, curve_set), target
    assert resolves('fallback', road_estimate)  # RoadScheduler's instance attribute


# --------------------------------------------------------------- test paths

def _test_paths():
    out = []
    for path in SOURCES + DOCS + sorted((ROOT / 'test').rglob('*.py')):
        for name in TEST_PATH.findall(path.read_text()):
            out.append((str(path.relative_to(ROOT)), name))
    return sorted(set(out))


def test_some_test_paths_are_named():
    assert len(_test_paths()) > 10


@pytest.mark.parametrize('where, name', _test_paths())
def test_a_named_test_path_exists(where, name):
    assert (ROOT / name).is_file(), f'{where} names {name}, which does not exist'

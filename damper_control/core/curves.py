"""Damping curves c(v_d): the paper's three forms, their validation and their parameter files.

A curve is an immutable value built once from validated parameters. ``curve(v)`` evaluates it
for any array of relative velocities (m/s) through the same compiled code the simulator and
the controller use (:func:`damper_control.core.laws.curve_raw`), clamped to [c_min, c_max].

Files are ROS 2 parameter YAML, the format ``controller_node --ros-args --params-file`` reads::

    controller_node:
      ros__parameters:
        c_min: 500.0
        c_max: 2000.0
        curve:
          form: multipoint            # or empirical, polynomial
          velocities: [-0.393, ..., 0.393]   # 8 increasing values, m/s
          coefficients: [...]                 # 8 values in [c_min, c_max], N s/m
          # empirical:  compression: [b0, b1, b2, b3], rebound: [b0, b1, b2, b3]  (eq. 28)
          # polynomial: compression: [a0, a1, a2, a3], rebound: [a0, a1, a2, a3]  (eq. 29)
        provenance: {...}            # free-form strings/numbers, ignored by the law
"""

from dataclasses import dataclass, field
import hashlib
import math
from typing import ClassVar

import numpy as np
import yaml

from damper_control.core import laws
from damper_control.core.fileio import atomic_write_text

FORMS = ('multipoint', 'empirical', 'polynomial')

# The relative velocities engineers use to specify dampers (paper section IV.B.2), m/s.
STANDARD_VELOCITIES = (-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393)

# Table 2 of the paper: bounds of the empirical formula's parameters (compression, rebound).
EMPIRICAL_BOUNDS = (
    ((-1e6, -0.1), (-1e4, -0.1), (0.1, 1e4), (0.1, 1e4)),
    ((0.1, 1e6), (0.1, 1e4), (0.1, 1e4), (0.1, 1e4)),
)

# Our choice (the paper gives none): each polynomial term may swing the whole damping range
# at |v| = 0.4 m/s; a0 spans [c_min, c_max]. Units N s/m, N s^2/m^2, N s^3/m^3, N s^4/m^4.
POLYNOMIAL_TERM_BOUNDS = (None, 1.0e4, 2.5e4, 6.0e4)


class CurveError(ValueError):
    """A curve parameter set or file is malformed; the message names the key."""


def _finite_vector(key, values, n=None):
    try:
        arr = np.array(values, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise CurveError(f'{key}: expected a list of numbers, got {values!r}') from None
    if isinstance(values, (str, bytes)) or np.ndim(values) != 1:
        raise CurveError(f'{key}: expected a list of numbers, got {values!r}')
    if n is not None and arr.size != n:
        raise CurveError(f'{key}: expected {n} values, got {arr.size}')
    if not np.all(np.isfinite(arr)):
        raise CurveError(f'{key}: values must be finite, got {arr.tolist()}')
    arr.setflags(write=False)
    return arr


def _limits(c_min, c_max):
    for key, val in (('c_min', c_min), ('c_max', c_max)):
        if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val):
            raise CurveError(f'{key}: expected a finite number, got {val!r}')
    if not 0.0 <= c_min < c_max:
        raise CurveError(f'c_min, c_max: need 0 <= c_min < c_max, got {c_min}, {c_max}')
    return float(c_min), float(c_max)


@dataclass(frozen=True)
class _Curve:
    c_min: float
    c_max: float
    packed: np.ndarray = field(init=False, repr=False, compare=False)
    form: ClassVar[str]  # the curve.form name, set by each concrete curve

    def __call__(self, v):
        """Damping coefficient (N s/m) at relative velocities v: any shape -> same shape."""
        return laws.evaluate(laws.CURVE, self.packed, v, c_min=self.c_min, c_max=self.c_max)

    @property
    def identity(self):
        """Short stable hash of the curve (form, parameters, limits) for diagnostics."""
        h = hashlib.sha1(self.packed.tobytes())
        h.update(np.array([self.c_min, self.c_max]).tobytes())
        return h.hexdigest()[:12]

    def _freeze(self, packed):
        packed = np.ascontiguousarray(packed, dtype=np.float64)
        packed.setflags(write=False)
        object.__setattr__(self, 'packed', packed)


@dataclass(frozen=True)
class MultipointCurve(_Curve):
    """Linear interpolation of coefficients at increasing velocities; ends held beyond."""

    velocities: np.ndarray
    coefficients: np.ndarray

    form = 'multipoint'

    def __post_init__(self):
        _limits(self.c_min, self.c_max)
        v = _finite_vector('curve.velocities', self.velocities)
        c = _finite_vector('curve.coefficients', self.coefficients)
        if v.size < 2:
            raise CurveError('curve.velocities: need at least 2 breakpoints')
        if c.size != v.size:
            raise CurveError(f'curve.coefficients: expected {v.size} values (one per '
                             f'velocity), got {c.size}')
        if np.any(np.diff(v) <= 0.0):
            raise CurveError(f'curve.velocities: must be strictly increasing, got {v.tolist()}')
        if np.any(c < self.c_min) or np.any(c > self.c_max):
            raise CurveError(f'curve.coefficients: values must lie in [c_min, c_max] = '
                             f'[{self.c_min}, {self.c_max}], got {c.tolist()}')
        object.__setattr__(self, 'velocities', v)
        object.__setattr__(self, 'coefficients', c)
        self._freeze(np.concatenate(([laws.FORM_MULTIPOINT, v.size], v, c)))

    def to_params(self):
        """Return the ``curve.*`` parameters as plain Python values."""
        return {'form': self.form, 'velocities': self.velocities.tolist(),
                'coefficients': self.coefficients.tolist()}


@dataclass(frozen=True)
class _TwoSidedCurve(_Curve):
    compression: np.ndarray
    rebound: np.ndarray
    _code: ClassVar[int]  # the laws.FORM_* code of the packed curve

    def __post_init__(self):
        _limits(self.c_min, self.c_max)
        comp = _finite_vector('curve.compression', self.compression, 4)
        reb = _finite_vector('curve.rebound', self.rebound, 4)
        self._check(comp, reb)
        object.__setattr__(self, 'compression', comp)
        object.__setattr__(self, 'rebound', reb)
        self._freeze(np.concatenate(([self._code], comp, reb)))

    def _check(self, comp, reb):
        pass

    def to_params(self):
        """Return the ``curve.*`` parameters as plain Python values."""
        return {'form': self.form, 'compression': self.compression.tolist(),
                'rebound': self.rebound.tolist()}


@dataclass(frozen=True)
class EmpiricalCurve(_TwoSidedCurve):
    """Eq. 28, c = b0 v (b1 + b2 v) / (b0 v^2 + b1 + b2 v) + b3 v, per stroke direction."""

    form = 'empirical'
    _code = laws.FORM_EMPIRICAL

    def _check(self, comp, reb):
        for name, vec, bounds in (('compression', comp, EMPIRICAL_BOUNDS[0]),
                                  ('rebound', reb, EMPIRICAL_BOUNDS[1])):
            for i, (x, (lo, hi)) in enumerate(zip(vec, bounds)):
                if not lo <= x <= hi:
                    raise CurveError(f'curve.{name}[{i}] (beta_{i}): {x} outside the '
                                     f"paper's Table 2 range [{lo}, {hi}]")


@dataclass(frozen=True)
class PolynomialCurve(_TwoSidedCurve):
    """Eq. 29, c = a3 v^3 + a2 v^2 + a1 v + a0, one coefficient set per stroke direction.

    Coefficients are listed from a0 to a3.
    """

    form = 'polynomial'
    _code = laws.FORM_POLYNOMIAL


def curve_from_params(params, c_min=None, c_max=None):
    """Build a curve from a ``curve`` parameter mapping (nested or ``curve.``-dotted keys).

    ``params`` may hold ``c_min``/``c_max`` beside ``curve``; explicit arguments override.
    Raises :class:`CurveError` naming the key and the problem.
    """
    if not isinstance(params, dict):
        raise CurveError(f'expected a mapping of parameters, got {type(params).__name__}')
    params = _nest(params)
    c_min = params.get('c_min') if c_min is None else c_min
    c_max = params.get('c_max') if c_max is None else c_max
    if c_min is None or c_max is None:
        raise CurveError('c_min, c_max: missing')
    curve = params.get('curve')
    if not isinstance(curve, dict):
        raise CurveError('curve: missing (expected curve.form and its parameters)')
    form = curve.get('form')
    if form not in FORMS:
        raise CurveError(f'curve.form: expected one of {list(FORMS)}, got {form!r}')
    c_min, c_max = _limits(c_min, c_max)
    keys = {'multipoint': ('velocities', 'coefficients'),
            'empirical': ('compression', 'rebound'),
            'polynomial': ('compression', 'rebound')}[form]
    for key in keys:
        if key not in curve:
            raise CurveError(f'curve.{key}: missing for form {form}')
    cls = {'multipoint': MultipointCurve, 'empirical': EmpiricalCurve,
           'polynomial': PolynomialCurve}[form]
    return cls(c_min, c_max, curve[keys[0]], curve[keys[1]])


def _nest(flat):
    """Turn ``{'curve.form': x}`` into ``{'curve': {'form': x}}``; nested input is kept."""
    out: dict = {}
    for key, val in flat.items():
        parts = str(key).split('.')
        node = out
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise CurveError(f'{key}: conflicts with a scalar parameter')
        if isinstance(val, dict):
            node.setdefault(parts[-1], {}).update(_nest(val))
        else:
            node[parts[-1]] = val
    return out


def read_yaml(path):
    """Return the document of a YAML file; CurveError (a ValueError) if unreadable."""
    try:
        with open(path, encoding='utf-8') as fh:
            return yaml.safe_load(fh)
    except OSError as exc:
        raise CurveError(f'{path}: cannot read ({exc.strerror})') from None
    except yaml.YAMLError as exc:
        raise CurveError(f'{path}: not valid YAML ({exc})') from None


def read_node_params(path, node_name=None):
    """Return the ``ros__parameters`` mapping of a ROS 2 parameter file.

    With ``node_name`` None the file must hold exactly one node (or ``/**``).
    """
    doc = read_yaml(path)
    if not isinstance(doc, dict) or not doc:
        raise CurveError(f'{path}: expected "<node>: ros__parameters: ..." at the top')
    if node_name is None:
        if len(doc) != 1:
            raise CurveError(f'{path}: holds nodes {sorted(doc)}; say which one')
        node_name = next(iter(doc))
    section = doc.get(node_name, doc.get('/**'))
    if not isinstance(section, dict) or not isinstance(section.get('ros__parameters'), dict):
        raise CurveError(f'{path}: {node_name}.ros__parameters missing')
    return section['ros__parameters']


def load_curve(path, node_name=None):
    """Load and validate a curve parameter file; returns ``(curve, provenance)``."""
    params = read_node_params(path, node_name)
    try:
        curve = curve_from_params(params)
    except CurveError as exc:
        raise CurveError(f'{path}: {exc}') from None
    prov = params.get('provenance', {})
    return curve, dict(prov) if isinstance(prov, dict) else {}


def check_model(provenance, model, where):
    """Refuse a curve or set made for another vehicle model (ValueError naming both).

    ``provenance``: the file's (optimize_curve writes ``model``); without one nothing is
    known and nothing is refused. A curve is optimized for one plant: on another one its
    limits may fit and its result is still wrong.
    """
    made = (provenance or {}).get('model')
    if made is not None and model is not None and str(made) != str(model):
        raise ValueError(f'{where}: made for the model {made} (its provenance), not '
                         f'{model}; use a curve of {model}')


def curve_document(curve, provenance=None, node_name='controller_node', mode='curve',
                   dampers=None):
    """Return the parameter-file document (a dict) for a curve.

    ``dampers``: the damper names the curve is for (the controller's ``dampers``), if given.
    """
    body = {'mode': mode}
    if dampers is not None:
        body['dampers'] = [str(d) for d in dampers]
    body.update({'c_min': curve.c_min, 'c_max': curve.c_max, 'curve': curve.to_params()})
    if provenance:
        body['provenance'] = {str(k): _plain(v) for k, v in provenance.items()}
    return {node_name: {'ros__parameters': body}}


def _plain(v):
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_plain(x) for x in v]
    return v


def save_curve(path, curve, provenance=None, node_name='controller_node', header=None,
               dampers=None):
    """Write a curve parameter file atomically (temp file + rename: never a half file)."""
    save_document(path, curve_document(curve, provenance, node_name, dampers=dampers), header)


def save_document(path, doc, header=None):
    """Write a parameter-file document (dict) as YAML atomically, ``header`` as comments."""
    text = yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=99)
    if header:
        text = ''.join(f'# {line}\n' for line in header.splitlines()) + text
    atomic_write_text(path, text, prefix='.curve-')


# --- the search spaces the optimizer explores -------------------------------------------

def _empirical_box():
    """Table 2 as ``(signs (8,), log10 |lower| (8,), log10 |upper| (8,))``.

    Every Table 2 interval keeps one sign, so ``beta = sign 10^z`` maps a box in ``z`` onto it.
    """
    b = np.array(EMPIRICAL_BOUNDS[0] + EMPIRICAL_BOUNDS[1])
    signs = np.sign(b[:, 0])
    mag = np.sort(np.abs(b), axis=1)
    return signs, np.log10(mag[:, 0]), np.log10(mag[:, 1])


def search_bounds(form, c_min, c_max, n_points=len(STANDARD_VELOCITIES)):
    """Box of the optimizer's design vector for a form: ``-> (lower (d,), upper (d,))``.

    multipoint: the 8 damping values, each in [c_min, c_max]. polynomial: a0..a3 per stroke
    direction (:data:`POLYNOMIAL_TERM_BOUNDS`). empirical: ``z = log10 |beta|`` per parameter
    (compression then rebound, the signs fixed by Table 2). Table 2 spans up to seven decades;
    a swarm uniform in ``beta`` itself would almost never visit the small values.
    """
    if form == 'multipoint':
        return np.full(n_points, float(c_min)), np.full(n_points, float(c_max))
    if form == 'empirical':
        _, lo, hi = _empirical_box()
        return lo, hi
    if form == 'polynomial':
        hi = np.array([c_max] + list(POLYNOMIAL_TERM_BOUNDS[1:]), dtype=float)
        lo = np.array([c_min] + [-x for x in POLYNOMIAL_TERM_BOUNDS[1:]], dtype=float)
        return np.concatenate((lo, lo)), np.concatenate((hi, hi))
    raise CurveError(f'curve.form: expected one of {list(FORMS)}, got {form!r}')


def design_to_parameters(form, x):
    """Curve parameters of design vectors: ``(P, d) -> (P, d)`` (a new array).

    The identity but for the empirical form, where ``beta = sign 10^z`` (see
    :func:`search_bounds`), clipped into Table 2 against rounding.
    """
    x = np.array(np.atleast_2d(x), dtype=np.float64)
    if form != 'empirical':
        return x
    signs, lo, hi = _empirical_box()
    b = np.array(EMPIRICAL_BOUNDS[0] + EMPIRICAL_BOUNDS[1])
    return np.clip(signs * 10.0 ** np.clip(x, lo, hi), b[:, 0], b[:, 1])


def pack_batch(form, x, velocities=STANDARD_VELOCITIES):
    """Packed law parameters for a batch of design vectors: ``(P, d) -> (P, n_packed)``."""
    x = design_to_parameters(form, x)
    n = x.shape[0]
    if form == 'multipoint':
        v = np.asarray(velocities, dtype=np.float64)
        head = np.tile(np.concatenate(([laws.FORM_MULTIPOINT, v.size], v)), (n, 1))
        return np.ascontiguousarray(np.hstack((head, x)))
    code = {'empirical': laws.FORM_EMPIRICAL, 'polynomial': laws.FORM_POLYNOMIAL}.get(form)
    if code is None:
        raise CurveError(f'curve.form: expected one of {list(FORMS)}, got {form!r}')
    return np.ascontiguousarray(np.hstack((np.full((n, 1), float(code)), x)))


def from_vector(form, x, c_min, c_max, velocities=STANDARD_VELOCITIES):
    """Curve value from one design vector ``(d,)`` (the inverse of the optimizer's packing)."""
    x = np.asarray(x, dtype=np.float64)
    if form == 'multipoint':
        return MultipointCurve(c_min, c_max, velocities, np.clip(x, c_min, c_max))
    if form == 'empirical':
        b = design_to_parameters(form, x)[0]
        return EmpiricalCurve(c_min, c_max, b[:4], b[4:])
    if form == 'polynomial':
        return PolynomialCurve(c_min, c_max, x[:4], x[4:])
    raise CurveError(f'curve.form: expected one of {list(FORMS)}, got {form!r}')

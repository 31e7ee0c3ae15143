"""Curve sets: one damping curve per (road class, speed), blended linearly in speed.

A curve set holds a grid of curves, ``grades`` (ISO 8608 letters, rough order) by
``speeds_kmh`` (increasing), all with the same limits [c_min, c_max], the constraint they
were optimized under and the provenance of every cell. A parameter file holds it under
``curve_set:`` where a single-curve file holds ``curve:``; :func:`load_curve_set` reads both
(a single curve is a 1 x 1 set), so the controller loads either::

    controller_node:
      ros__parameters:
        mode: curve
        c_min: 500.0
        c_max: 2000.0
        curve_set:
          grades: [B, C, D, E]
          speeds_kmh: [30.0, 50.0, 70.0, 90.0]
          default_grade: D              # the fallback curve (see road_estimate)
          default_speed_kmh: 50.0       # the fallback speed when the speed is unknown
          constraint: {max_travel_rms: 0.03}     # what every cell meets (m), may be empty
          cells:
            B_30: {form: multipoint, velocities: [...], coefficients: [...]}
            ...                         # key <grade>_<speed>, '.' of the speed written 'p'
        provenance: {..., cells: {B_30: {...}, ...}}

Every value is a ROS 2 parameter (nested mappings of scalars and homogeneous lists).

Blending rule. The set is evaluated for a weight vector ``w`` over its cells (``w >= 0``,
``sum w = 1``): ``c(v) = sum_i w_i clamp(c_i(v))``. Between two grid speeds the weights of a
class are ``1 - lam`` and ``lam`` on the neighbouring speeds (``lam`` linear in speed);
beyond the grid the end speed is held. The result always lies between the smallest and the
largest of the weighted curves at that v, hence in [c_min, c_max].

- Multipoint curves with the same breakpoints blend coefficient by coefficient: the blended
  curve is the multipoint curve with coefficients ``sum_i w_i coef_i``. This *is* the output
  blend above, exactly: linear interpolation is linear in its coefficients, and coefficients
  in [c_min, c_max] never reach the clamp. :meth:`CurveSet.blended_packed` returns it.
- Polynomial curves: the output blend equals coefficient blending wherever no weighted curve
  is clamped; where one is, the clamped outputs are blended (not the raw polynomials).
- Empirical curves (eq. 28 is not linear in its parameters), multipoint curves with
  different breakpoints and sets of mixed forms: the clamped outputs are blended. No
  parameter blend is formed.
"""

from dataclasses import dataclass, field
import hashlib
import math
from typing import Optional

import numpy as np

from damper_control.core import curves, laws

ISO_GRADES = 'ABCDEFGH'


def cell_key(grade, speed_kmh):
    """Return the file key of a cell, e.g. ``('B', 30.0) -> 'B_30'``, ``32.5 -> 'B_32p5'``."""
    return f'{grade}_{float(speed_kmh):g}'.replace('.', 'p')


def _grades(values):
    if isinstance(values, str) or not isinstance(values, (list, tuple)) or not values:
        raise curves.CurveError(f'curve_set.grades: expected a list of ISO 8608 letters, got '
                                f'{values!r}')
    out = tuple(str(g).strip().upper() for g in values)
    if any(g not in ISO_GRADES or len(g) != 1 for g in out):
        raise curves.CurveError(f'curve_set.grades: expected letters of {ISO_GRADES}, got '
                                f'{list(values)}')
    idx = [ISO_GRADES.index(g) for g in out]
    if any(b <= a for a, b in zip(idx, idx[1:])):
        raise curves.CurveError(f'curve_set.grades: must be distinct and in order '
                                f'(smooth to rough), got {list(out)}')
    return out


def _speeds(values):
    arr = curves._finite_vector('curve_set.speeds_kmh', values)
    if arr.size < 1 or np.any(arr <= 0.0) or np.any(np.diff(arr) <= 0.0):
        raise curves.CurveError(f'curve_set.speeds_kmh: expected increasing values > 0, got '
                                f'{arr.tolist()}')
    return arr


@dataclass(frozen=True, eq=False)
class CurveSet:
    """A grid of curves ``cells[g][s]`` for grades ``g`` and speeds ``s`` (km/h).

    ``cells``: tuple (n_grades,) of tuples (n_speeds,) of curves, all with the set's limits.
    ``constraint``: the limits the cells meet (e.g. ``{'max_travel_rms': 0.03}``, m).
    ``provenance``: free-form; ``cell_provenance`` maps cell keys to their provenance.
    """

    grades: tuple
    speeds_kmh: np.ndarray
    cells: tuple
    default_grade: str = 'D'
    default_speed_kmh: Optional[float] = None  # None: the grid speed nearest 50 km/h
    constraint: dict = field(default_factory=dict)
    provenance: dict = field(default_factory=dict, compare=False)
    cell_provenance: dict = field(default_factory=dict, compare=False)
    # Derived in __post_init__: the cells in row order, and the stacked coefficients when
    # they blend coefficient by coefficient (None otherwise).
    _flat: tuple = field(init=False, repr=False, compare=False)
    _coefficients: Optional[np.ndarray] = field(init=False, repr=False, compare=False)
    _coords: np.ndarray = field(init=False, repr=False, compare=False)  # grades' class index

    def __post_init__(self):
        grades = _grades(list(self.grades))
        speeds = _speeds(self.speeds_kmh)
        cells = tuple(tuple(row) for row in self.cells)
        if len(cells) != len(grades) or any(len(row) != speeds.size for row in cells):
            raise curves.CurveError(f'curve_set: expected {len(grades)} x {speeds.size} '
                                    f'cells (grades x speeds)')
        flat = [c for row in cells for c in row]
        if not all(isinstance(c, curves._Curve) for c in flat):
            raise curves.CurveError('curve_set: every cell must be a curve')
        limits = {(c.c_min, c.c_max) for c in flat}
        if len(limits) != 1:
            raise curves.CurveError(f'curve_set: cells disagree on [c_min, c_max]: '
                                    f'{sorted(limits)}')
        default = str(self.default_grade).strip().upper()
        if default not in grades:
            raise curves.CurveError(f'curve_set.default_grade: {self.default_grade!r} is not '
                                    f'one of the grades {list(grades)}')
        dspeed = self.default_speed_kmh
        if dspeed is None:
            dspeed = float(speeds[np.argmin(np.abs(speeds - 50.0))])
        if isinstance(dspeed, bool) or not isinstance(dspeed, (int, float)) \
                or not (math.isfinite(dspeed) and dspeed > 0):
            raise curves.CurveError(f'curve_set.default_speed_kmh: expected a number > 0, '
                                    f'got {dspeed!r}')
        if not isinstance(self.constraint, dict):
            raise curves.CurveError('curve_set.constraint: expected a mapping')
        for key, val in self.constraint.items():
            if isinstance(val, bool) or not isinstance(val, (int, float)) \
                    or not (math.isfinite(val) and val > 0):
                raise curves.CurveError(f'curve_set.constraint.{key}: expected a number > 0, '
                                        f'got {val!r}')
        object.__setattr__(self, 'grades', grades)
        object.__setattr__(self, 'speeds_kmh', speeds)
        object.__setattr__(self, 'cells', cells)
        object.__setattr__(self, 'default_grade', default)
        object.__setattr__(self, 'default_speed_kmh', float(dspeed))
        object.__setattr__(self, 'constraint', dict(self.constraint))
        object.__setattr__(self, '_flat', tuple(flat))
        object.__setattr__(self, '_coords', np.array([float(ISO_GRADES.index(g))
                                                      for g in grades]))
        # The coefficient blend applies when every cell is multipoint on one breakpoint set.
        common = None
        if all(c.form == 'multipoint' for c in flat) and len(
                {c.velocities.tobytes() for c in flat}) == 1:
            common = np.stack([c.coefficients for c in flat])
            common.setflags(write=False)
        object.__setattr__(self, '_coefficients', common)

    @property
    def c_min(self):
        """Softest setting (N s/m), common to all cells."""
        return self._flat[0].c_min

    @property
    def c_max(self):
        """Hardest setting (N s/m), common to all cells."""
        return self._flat[0].c_max

    @property
    def identity(self):
        """Short stable hash of the set (grid, cells, limits) for diagnostics."""
        h = hashlib.sha1(','.join(self.grades).encode())
        h.update(self.speeds_kmh.tobytes())
        for c in self._flat:
            h.update(c.identity.encode())
        return h.hexdigest()[:12]

    @property
    def n_cells(self):
        """Number of cells, n_grades * n_speeds; weight vectors have this length."""
        return len(self._flat)

    @property
    def coefficient_blend(self):
        """True if all cells are multipoint on the same breakpoints (blend by coefficients)."""
        return self._coefficients is not None

    def curve(self, grade, speed_kmh):
        """Return the curve of a grid cell (exact grade letter and grid speed)."""
        g = self.grades.index(str(grade).upper())
        hit = np.flatnonzero(self.speeds_kmh == float(speed_kmh))
        if not hit.size:
            raise KeyError(f'speed {speed_kmh} km/h is not on the grid {self.speeds_kmh}')
        return self.cells[g][int(hit[0])]

    def cell_index(self, g, s):
        """Return the flat index of cell (grade index g, speed index s)."""
        return g * self.speeds_kmh.size + s

    def target_weights(self, grade_index, speed_kmh, out=None):
        """Return the weights of class ``grade_index`` at a speed: ``-> (n_cells,)``.

        ``speed_kmh`` beyond the grid holds the end speed; ``out`` (n_cells,) is filled in
        place when given (no allocation).
        """
        w = np.zeros(self.n_cells) if out is None else out
        w[:] = 0.0
        s = self.speeds_kmh
        base = grade_index * s.size
        if s.size == 1 or speed_kmh <= s[0]:
            w[base] = 1.0
            return w
        if speed_kmh >= s[-1]:
            w[base + s.size - 1] = 1.0
            return w
        j = int(np.searchsorted(s, speed_kmh, side='right')) - 1
        lam = (speed_kmh - s[j]) / (s[j + 1] - s[j])
        w[base + j] = 1.0 - lam
        w[base + j + 1] = lam
        return w

    def class_weights(self, q, speed_kmh, out=None):
        """Return the weights at a continuous class ``q`` and a speed: ``-> (n_cells,)``.

        ``q`` is the ISO class coordinate (A = 0, B = 1, ...; ``road_estimate.
        class_coordinate``); between two grades of the set the weights are ``1 - mu`` and
        ``mu`` (``mu`` linear in q), each spread over the two neighbouring speeds as
        :meth:`target_weights` does. Below the smoothest grade the smoothest is used, above
        the roughest the roughest (never a harder curve for a smoother road). ``out`` is
        filled in place when given (no allocation).
        """
        w = self.target_weights(0, speed_kmh, out)
        coords = self._coords
        n = coords.size
        if n == 1 or not q > coords[0]:
            return w
        if q >= coords[-1]:
            self.target_weights(n - 1, speed_kmh, w)
            return w
        i = 0
        while q >= coords[i + 1]:
            i += 1
        mu = (q - coords[i]) / (coords[i + 1] - coords[i])
        ns = self.speeds_kmh.size
        # The speed weights of grade 0 (row 0) moved to rows i and i + 1.
        for j in range(ns):
            x = w[j]
            w[j] = 0.0
            w[i * ns + j] += (1.0 - mu) * x
            w[(i + 1) * ns + j] += mu * x
        return w

    def evaluate(self, weights, v, out=None):
        """Return the blend ``c(v) = sum_i w_i clamp(c_i(v))``: ``(n_cells,), (n,) -> (n,)``.

        ``v`` holds one relative velocity per damper (m/s); works for every form.
        """
        v = np.asarray(v, dtype=np.float64)
        out = np.zeros(v.shape) if out is None else out
        out[...] = 0.0
        for wi, cell in zip(weights, self._flat):
            if wi > 0.0:
                out += wi * cell(v)
        return out

    def blended_packed(self, weights, out=None):
        """Return the packed coefficient blend: ``(n_cells,) -> (2 + 2 n_bp,)``.

        Only for :attr:`coefficient_blend` sets (ValueError otherwise); evaluate it with
        :func:`damper_control.core.laws.commands`. ``out`` is filled in place when given.
        """
        if self._coefficients is None:
            raise ValueError('curve set: cells are not multipoint curves on one breakpoint '
                             'set; blend outputs with evaluate()')
        ref = self._flat[0].packed
        n = int(ref[1])
        if out is None:
            out = np.empty(ref.size)
        out[:2 + n] = ref[:2 + n]
        np.dot(weights, self._coefficients, out=out[2 + n:])
        return out

    def spread(self, v, mask=None):
        """Return the largest minus the smallest clamped cell output at each v: ``(n,) -> (n,)``.

        ``mask`` (n_cells,) bool limits it to some cells (e.g. those with weight > 0).
        """
        v = np.asarray(v, dtype=np.float64)
        vals = np.stack([c(v) for i, c in enumerate(self._flat) if mask is None or mask[i]])
        return vals.max(axis=0) - vals.min(axis=0)

    @classmethod
    def single(cls, curve, grade='D', speed_kmh=50.0, provenance=None):
        """Return a 1 x 1 set of one curve (what a single-curve file loads as)."""
        return cls((grade,), np.array([speed_kmh], dtype=np.float64), ((curve,),),
                   default_grade=grade, default_speed_kmh=float(speed_kmh),
                   provenance=dict(provenance or {}))

    def to_params(self):
        """Return the ``curve_set.*`` parameters as plain Python values."""
        cells = {cell_key(g, s): self.cells[i][j].to_params()
                 for i, g in enumerate(self.grades) for j, s in enumerate(self.speeds_kmh)}
        return {'grades': list(self.grades), 'speeds_kmh': self.speeds_kmh.tolist(),
                'default_grade': self.default_grade,
                'default_speed_kmh': self.default_speed_kmh,
                'constraint': {k: float(v) for k, v in self.constraint.items()},
                'cells': cells}


# Neighbouring speeds of a scheduled set at most this factor apart: on the ISO road the
# excitation goes with Gq times speed, and a factor 2 in speed is half a class.
MAX_SPEED_RATIO = 2.0


def check_schedulable(cset, name='curve set'):
    """Refuse a set the road schedule would blend across a gap; CurveError naming it.

    The grades must be neighbouring ISO classes (no class missing between two), the
    speeds at most :data:`MAX_SPEED_RATIO` apart, and every cell of one form (a blend of
    outputs across forms is well defined, but a set of mixed forms is a mistake of its
    maker: the optimizer writes one form).
    """
    idx = [ISO_GRADES.index(g) for g in cset.grades]
    missing = [ISO_GRADES[k] for a, b in zip(idx, idx[1:]) for k in range(a + 1, b)]
    if missing:
        raise curves.CurveError(f'{name}: grades {"".join(cset.grades)} leave a gap in Gq '
                                f'(no cell for {", ".join(missing)}): the schedule would '
                                'blend across it')
    s = cset.speeds_kmh
    wide = [(float(a), float(b)) for a, b in zip(s, s[1:]) if b > MAX_SPEED_RATIO * a]
    if wide:
        raise curves.CurveError(f'{name}: speeds {wide[0][0]:g} -> {wide[0][1]:g} km/h leave '
                                f'a gap (more than a factor {MAX_SPEED_RATIO:g} apart)')
    forms = sorted({c.form for c in cset._flat})
    if len(forms) > 1:
        raise curves.CurveError(f'{name}: cells of different forms {forms}: one form per set')
    return cset


def curve_set_from_params(params):
    """Build a :class:`CurveSet` from ``ros__parameters`` holding ``curve_set`` or ``curve``.

    A ``curve`` (single curve) gives a 1 x 1 set whose grade and speed come from its
    provenance (``road_grade``, ``speed_kmh``; D and 50 km/h if absent). Raises
    :class:`~damper_control.core.curves.CurveError` naming the key.
    """
    if not isinstance(params, dict):
        raise curves.CurveError(f'expected a mapping of parameters, got {type(params).__name__}')
    params = curves._nest(params)
    prov = params.get('provenance')
    prov = dict(prov) if isinstance(prov, dict) else {}
    if 'curve_set' not in params:
        curve = curves.curve_from_params(params)
        grade = str(prov.get('road_grade', 'D')).upper()
        speed = prov.get('speed_kmh', 50.0)
        if grade not in ISO_GRADES or len(grade) != 1:
            grade = 'D'
        if isinstance(speed, bool) or not isinstance(speed, (int, float)) or not speed > 0:
            speed = 50.0
        return CurveSet.single(curve, grade, float(speed), prov)
    cs = params['curve_set']
    if not isinstance(cs, dict):
        raise curves.CurveError('curve_set: expected a mapping (grades, speeds_kmh, cells)')
    for key in ('grades', 'speeds_kmh', 'cells'):
        if key not in cs:
            raise curves.CurveError(f'curve_set.{key}: missing')
    grades = _grades(cs['grades'])
    speeds = _speeds(cs['speeds_kmh'])
    c_min, c_max = params.get('c_min'), params.get('c_max')
    if not isinstance(cs['cells'], dict):
        raise curves.CurveError('curve_set.cells: expected a mapping <grade>_<speed>: curve')
    expected = {cell_key(g, s) for g in grades for s in speeds}
    extra = sorted(set(cs['cells']) - expected)
    if extra:
        raise curves.CurveError(f'curve_set.cells: unknown cells {extra} (grid '
                                f'{list(grades)} x {speeds.tolist()} km/h)')
    rows = []
    for g in grades:
        row = []
        for s in speeds:
            key = cell_key(g, s)
            if key not in cs['cells']:
                raise curves.CurveError(f'curve_set.cells.{key}: missing')
            try:
                row.append(curves.curve_from_params({'curve': cs['cells'][key]}, c_min, c_max))
            except curves.CurveError as exc:
                raise curves.CurveError(f'curve_set.cells.{key}: {exc}') from None
        rows.append(tuple(row))
    cell_prov = prov.pop('cells', {})
    return CurveSet(grades, speeds, tuple(rows), cs.get('default_grade', 'D'),
                    cs.get('default_speed_kmh'), dict(cs.get('constraint') or {}), prov,
                    dict(cell_prov) if isinstance(cell_prov, dict) else {})


def load_curve_set(path, node_name=None):
    """Load a curve-set file or a single-curve file as a :class:`CurveSet`."""
    params = curves.read_node_params(path, node_name)
    try:
        return curve_set_from_params(params)
    except curves.CurveError as exc:
        raise curves.CurveError(f'{path}: {exc}') from None


def is_curve_set_file(path, node_name=None):
    """Return True if a parameter file holds ``curve_set`` (not a single ``curve``)."""
    return 'curve_set' in curves._nest(curves.read_node_params(path, node_name))


def curve_set_document(cset, node_name='controller_node', dampers=None):
    """Return the parameter-file document (a dict) of a curve set."""
    body: dict = {'mode': 'curve'}
    if dampers is not None:
        body['dampers'] = [str(d) for d in dampers]
    body.update({'c_min': cset.c_min, 'c_max': cset.c_max, 'curve_set': cset.to_params()})
    prov = {str(k): curves._plain(v) for k, v in cset.provenance.items()}
    if cset.cell_provenance:
        prov['cells'] = {k: {str(a): curves._plain(b) for a, b in v.items()}
                         for k, v in cset.cell_provenance.items()}
    if prov:
        body['provenance'] = prov
    return {node_name: {'ros__parameters': body}}


def commands(cset, weights, v_d, packed=None, out=None):
    """Return the commands of a blended set for all dampers: ``(n_cells,), (m,) -> (m,)`` N s/m.

    Coefficient-blend sets go through the compiled curve law (``packed``, a scratch vector
    from :meth:`CurveSet.blended_packed`, is then reused); others blend the outputs.
    """
    v_d = np.asarray(v_d, dtype=np.float64)
    if out is None:
        out = np.empty(v_d.shape)
    if not cset.coefficient_blend:
        return cset.evaluate(weights, v_d, out)
    packed = cset.blended_packed(weights, packed)
    zeros = np.zeros(v_d.shape)
    return laws.commands(laws.CURVE, packed, v_d, zeros, zeros, zeros, cset.c_min,
                         cset.c_max, out)


def save_curve_set(path, cset, node_name='controller_node', header=None, dampers=None):
    """Write a curve-set file atomically (never a half file)."""
    curves.save_document(path, curve_set_document(cset, node_name, dampers), header)

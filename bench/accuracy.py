"""
rot_convert accuracy: worst rotation error over 1e6 random rotations and hard sets.

    python bench/accuracy.py [--n 1000000] [--seed 0] [--json bench/accuracy_results.json]

The full run (the defaults) writes bench/accuracy_results.json, committed: every figure of
README's Accuracy section and of docs/core.md's comes from it (``--markdown`` prints the table
they hold), and test_docs_accuracy.py checks that they still match it.

Reference matrices are computed in extended precision (numpy longdouble, 64-bit mantissa on
x86-64) from the exact float64 inputs, so the reference error (~1e-19) is far below what is
measured. Every figure is the largest rotation angle (rad) of R_ref^T R over the set (the
measure of issue 22; the Frobenius norm ||R - R_ref|| of earlier runs is about sqrt(2) times
it), after a round trip through the representation (input -> representation -> matrix),
rot_convert's array path unless said otherwise.

The hard sets are run through scipy's Rotation and transforms3d too (same inputs, their public
API), so the figures sit side by side:

- lock: Euler angles within 1e-3 .. 1e-12 rad of gimbal lock (and exactly at it), all 24
  conventions, random first and third angles;
- lock sweep: quaternions whose middle angle is 1e-17 .. 1e-11 rad from the lock (61
  distances, both sides, both locks, random first and third angles), built in longdouble and
  rounded once, so distances below the float spacing of pi/2 exist; quaternion -> Euler ->
  matrix through the single and the array path (issue 12, the band where angles are snapped);
- large: Euler triples whose three angles are all about 1e3, 1e6, 1e16 or 1e300 rad, and
  triples uniform in (-4 pi, 4 pi), all 24 conventions (e -> q -> R);
- tiny: rotations by 1e-9 and 1e-12 rad (and Euler triples of three angles uniform in
  (-1e-9, 1e-9), proper conventions included, whose negative middle angle comes back as
  (about pi, |b|, about pi));
- half turn: rotations within 0, 1e-12, 1e-9, 1e-6 rad of 180 degrees about random axes.
"""

import argparse
import datetime
import json
import math
import pathlib
import sys
import time
import warnings

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / 'rot_convert'))  # the source tree

import numpy as np  # noqa: E402

from rot_convert import convert, parse_convention  # noqa: E402
from rot_convert.testing import samples  # noqa: E402
from rot_convert.testing.samples import TF_SPELLINGS  # noqa: E402 - sxyz ... rzyz: all 24

LD = np.longdouble


# --------------------------------------------------------------------------- references

def ref_matrix_from_quat(q):
    """(N, 4) xyzw float64 -> (N, 3, 3) longdouble rotation matrices (q normalised in LD)."""
    q = q.astype(LD)
    q = q / np.sqrt((q * q).sum(axis=1))[:, None]
    x, y, z, w = q.T
    m = np.empty((len(q), 3, 3), dtype=LD)
    m[:, 0, 0] = 1 - 2 * (y * y + z * z)
    m[:, 0, 1] = 2 * (x * y - z * w)
    m[:, 0, 2] = 2 * (x * z + y * w)
    m[:, 1, 0] = 2 * (x * y + z * w)
    m[:, 1, 1] = 1 - 2 * (x * x + z * z)
    m[:, 1, 2] = 2 * (y * z - x * w)
    m[:, 2, 0] = 2 * (x * z - y * w)
    m[:, 2, 1] = 2 * (y * z + x * w)
    m[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def _elementary(axis, t):
    c, s = np.cos(t), np.sin(t)
    one, zero = np.ones_like(t), np.zeros_like(t)
    rows = {
        'x': [[one, zero, zero], [zero, c, -s], [zero, s, c]],
        'y': [[c, zero, s], [zero, one, zero], [-s, zero, c]],
        'z': [[c, -s, zero], [s, c, zero], [zero, zero, one]],
    }[axis]
    return np.moveaxis(np.array(rows, dtype=LD), [0, 1], [-2, -1])


def ref_matrix_from_euler(angles, spelling):
    """(N, 3) float64 angles -> longdouble matrices, straight from the definition."""
    conv = parse_convention(spelling)
    seq = conv.name[1:]
    a = angles.astype(LD)
    r = [_elementary(seq[k], a[:, k]) for k in range(3)]
    if conv.extrinsic:
        return r[2] @ r[1] @ r[0]
    return r[0] @ r[1] @ r[2]


def err(m, ref):
    """
    Return the worst rotation angle (rad) of R_ref^T R over the rows, in longdouble.

    The angle of M = R_ref^T R is atan2(|v|, (trace M - 1) / 2) with v the axial vector of
    (M - M^T) / 2, sin(angle) times the axis; what is left of M (its symmetric part) is how far
    R is from orthonormal, not how far it rotates.
    """
    mm = np.swapaxes(ref, 1, 2) @ m.reshape(-1, 3, 3).astype(LD)
    v = np.stack([mm[:, 2, 1] - mm[:, 1, 2], mm[:, 0, 2] - mm[:, 2, 0],
                  mm[:, 1, 0] - mm[:, 0, 1]], axis=1) / 2
    cos = (mm[:, 0, 0] + mm[:, 1, 1] + mm[:, 2, 2] - 1) / 2
    return float(np.arctan2(np.sqrt((v * v).sum(axis=1)), cos).max())


# --------------------------------------------------------------------------- the three libraries

def ours_euler_round_trip(angles, spelling):
    q = convert(angles, 'euler', 'quaternion', from_convention=spelling)
    e = convert(q, 'quaternion', 'euler', to_convention=spelling)
    return convert(e, 'euler', 'matrix', from_convention=spelling)


def scipy_euler_round_trip(angles, spelling):
    from scipy.spatial.transform import Rotation
    seq = parse_convention(spelling).scipy
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        e = Rotation.from_euler(seq, angles).as_euler(seq)
    return Rotation.from_euler(seq, e).as_matrix()


def t3d_euler_round_trip(angles, spelling):
    import transforms3d.euler as t3e
    out = []
    for a, b, c in angles:
        q = t3e.euler2quat(a, b, c, spelling)
        out.append(t3e.euler2mat(*t3e.quat2euler(q, spelling), spelling))
    return np.array(out)


def ours_euler_to_matrix(angles, spelling):
    """Euler angles -> quaternion -> matrix (the first leg alone: inputs of any size)."""
    q = convert(angles, 'euler', 'quaternion', from_convention=spelling)
    return convert(q, 'quaternion', 'matrix')


def scipy_euler_to_matrix(angles, spelling):
    from scipy.spatial.transform import Rotation
    return Rotation.from_euler(parse_convention(spelling).scipy, angles).as_matrix()


def t3d_euler_to_matrix(angles, spelling):
    import transforms3d.euler as t3e
    import transforms3d.quaternions as t3q
    return np.array([t3q.quat2mat(t3e.euler2quat(a, b, c, spelling)) for a, b, c in angles])


def ours_rep_round_trip(q, rep):
    return convert(convert(q, 'quaternion', rep, to_convention='rzxz'), rep, 'matrix',
                   from_convention='rzxz')


def scipy_rep_round_trip(q, rep):
    from scipy.spatial.transform import Rotation
    r = Rotation.from_quat(q)
    if rep == 'rotation_vector':
        return Rotation.from_rotvec(r.as_rotvec()).as_matrix()
    if rep == 'mrp':
        return Rotation.from_mrp(r.as_mrp()).as_matrix()
    if rep == 'matrix':
        return Rotation.from_matrix(r.as_matrix()).as_matrix()
    if rep == 'quaternion':
        return Rotation.from_quat(r.as_quat()).as_matrix()
    if rep == 'euler':
        with warnings.catch_warnings():
            warnings.simplefilter('ignore')
            return Rotation.from_euler('ZXZ', r.as_euler('ZXZ')).as_matrix()
    return None


def t3d_rep_round_trip(q, rep):
    import transforms3d.axangles as t3a
    import transforms3d.euler as t3e
    import transforms3d.quaternions as t3q
    out = []
    for x, y, z, w in q:
        wxyz = [w, x, y, z]
        if rep == 'matrix':
            out.append(t3q.quat2mat(t3q.mat2quat(t3q.quat2mat(wxyz))))
        elif rep in ('rotation_vector', 'axis_angle'):
            axis, angle = t3q.quat2axangle(wxyz)
            out.append(t3a.axangle2mat(axis, angle))
        elif rep == 'euler':
            out.append(t3e.euler2mat(*t3e.quat2euler(wxyz, 'rzxz'), 'rzxz'))
        elif rep == 'quaternion':
            out.append(t3q.quat2mat(wxyz))
        else:
            return None
    return np.array(out)


# --------------------------------------------------------------------------- sets

def lock_set(spelling, rng, per_distance=20):
    """Euler angles at (twice: both sides of 0) and 1e-3 .. 1e-12 rad from each lock, in range."""
    return samples.near_lock_euler(spelling, (0.0,) + samples.LOCK_DISTANCES, per_distance,
                                   rng)[0]


SWEEP_DISTANCES = np.logspace(-17, -11, 61)


def sweep_set(spelling, rng, per=10, distances=SWEEP_DISTANCES):
    """Quaternions (float64) of Euler triples with b = lock +- d, d in 1e-17 .. 1e-11 rad."""
    return samples.near_lock_quaternions(spelling, distances, per, rng)


def ours_sweep_round_trip(q, spelling):
    """Quaternion -> Euler -> matrix, worst of the array path and the single path."""
    e = convert(q, 'quaternion', 'euler', to_convention=spelling)
    singles = np.array([convert(row, 'quaternion', 'euler', to_convention=spelling)
                        for row in q.tolist()])
    return [convert(e, 'euler', 'matrix', from_convention=spelling),
            convert(singles, 'euler', 'matrix', from_convention=spelling)]


def scipy_sweep_round_trip(q, spelling):
    from scipy.spatial.transform import Rotation
    seq = parse_convention(spelling).scipy
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        e = Rotation.from_quat(q).as_euler(seq)
    return Rotation.from_euler(seq, e).as_matrix()


def t3d_sweep_round_trip(q, spelling):
    import transforms3d.euler as t3e
    return np.array([t3e.euler2mat(*t3e.quat2euler([w, x, y, z], spelling), spelling)
                     for x, y, z, w in q])


def large_set(rng, per=8, sizes=(1e3, 1e6, 1e16, 1e300)):
    """Euler triples whose three angles are all about each size (rad), random signs."""
    parts = [size * rng.uniform(1.0, 1.7, (per, 3)) * rng.choice([-1.0, 1.0], (per, 3))
             for size in sizes]
    return np.vstack(parts)


def half_turn_set(rng, per=2000):
    """Rotations by pi - 0, 1e-12, 1e-9, 1e-6 rad about random axes."""
    return samples.near_half_turn_quaternions(per, rng, samples.NEAR_HALF_TURN)


def tiny_set(rng, per=200, angles=(1e-9, 1e-12)):
    """Rotations by 1e-9 and 1e-12 rad about random axes."""
    return samples.quaternions_from_axis_angle(samples.random_unit_vectors(per * len(angles), rng),
                                               np.repeat(angles, per))


# --------------------------------------------------------------------------- main

REPS = tuple(samples.VALUE_COUNT)  # the seven representations, in the docs' order


def fmt(value):
    return '-' if value is None else '%.2e' % value


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--n', type=int, default=1_000_000, help='random rotations')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--json', help='write every figure to this file (the docs quote '
                        'bench/accuracy_results.json)')
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    start = time.perf_counter()
    rows = []

    # 1. random rotations, every representation (rot_convert only: 1e6 in Python loops would
    # take minutes for transforms3d; scipy is vectorised and shown too).
    # Not samples.random_quaternions, which flips every row to w >= 0: scipy's figures depend
    # on the sign it is given, and the table keeps the figures it always had.
    q = rng.normal(size=(args.n, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    ref = ref_matrix_from_quat(q)
    for rep in REPS:
        ours = err(ours_rep_round_trip(q, rep), ref)
        sci = scipy_rep_round_trip(q, rep)
        rows.append(('random %.0e' % args.n, rep, ours, None if sci is None else err(sci, ref),
                     None))
    angles = rng.uniform(-math.pi, math.pi, (args.n, 3))
    worst = 0.0
    for k, spelling in enumerate(TF_SPELLINGS):
        part = angles[k * (args.n // 24): (k + 1) * (args.n // 24)]
        worst = max(worst, err(ours_euler_round_trip(part, spelling),
                               ref_matrix_from_euler(part, spelling)))
    rows.append(('random %.0e' % args.n, 'euler, all 24 (e->q->e->R)', worst, None, None))

    # 1b. Euler angles beyond pi and of any size, all 24 conventions (e -> q -> R)
    wide = rng.uniform(-4 * math.pi, 4 * math.pi, (args.n, 3))
    big = large_set(rng)
    for name, sets in (('random %.0e, angles in (-4 pi, 4 pi)' % args.n, wide),
                       ('angles ~1e3, 1e6, 1e16, 1e300 rad', big)):
        worst = {'ours': 0.0, 'scipy': 0.0, 't3d': 0.0}
        for k, spelling in enumerate(TF_SPELLINGS):
            part = sets[k * (len(sets) // 24): (k + 1) * (len(sets) // 24)] \
                if sets is wide else sets
            ref_e = ref_matrix_from_euler(part, spelling)
            worst['ours'] = max(worst['ours'], err(ours_euler_to_matrix(part, spelling), ref_e),
                                err(np.array([convert(convert(list(a), 'euler', 'quaternion',
                                                              from_convention=spelling),
                                                      'quaternion', 'matrix')
                                              for a in part[:2000].tolist()]), ref_e[:2000]))
            if sets is big:
                worst['scipy'] = max(worst['scipy'], err(scipy_euler_to_matrix(part, spelling),
                                                         ref_e))
                worst['t3d'] = max(worst['t3d'], err(t3d_euler_to_matrix(part, spelling), ref_e))
        rows.append((name, 'euler, all 24 (e->q->R), single and array path', worst['ours'],
                     worst['scipy'] if sets is big else None,
                     worst['t3d'] if sets is big else None))

    # 2. gimbal lock, all 24 conventions
    worst = {'ours': 0.0, 'scipy': 0.0, 't3d': 0.0}
    for spelling in TF_SPELLINGS:
        a = lock_set(spelling, rng)
        ref_e = ref_matrix_from_euler(a, spelling)
        worst['ours'] = max(worst['ours'], err(ours_euler_round_trip(a, spelling), ref_e))
        worst['scipy'] = max(worst['scipy'], err(scipy_euler_round_trip(a, spelling), ref_e))
        worst['t3d'] = max(worst['t3d'], err(t3d_euler_round_trip(a, spelling), ref_e))
    rows.append(('lock 0, 1e-3..1e-12', 'euler, all 24', worst['ours'], worst['scipy'],
                 worst['t3d']))

    # 2b. the snapped band: 1e-17 .. 1e-11 rad from the lock, all 24 conventions
    worst = {'ours': 0.0, 'scipy': 0.0, 't3d': 0.0}
    for spelling in TF_SPELLINGS:
        qs = sweep_set(spelling, rng)
        ref_q = ref_matrix_from_quat(qs)
        worst['ours'] = max([worst['ours']] + [err(m, ref_q)
                                               for m in ours_sweep_round_trip(qs, spelling)])
        worst['scipy'] = max(worst['scipy'], err(scipy_sweep_round_trip(qs, spelling), ref_q))
        worst['t3d'] = max(worst['t3d'], err(t3d_sweep_round_trip(qs, spelling), ref_q))
    rows.append(('lock sweep 1e-17..1e-11', 'q->euler, all 24', worst['ours'], worst['scipy'],
                 worst['t3d']))

    # 3. tiny and half-turn rotations, every representation
    for name, qs in (('tiny 1e-9, 1e-12', tiny_set(rng)),
                     ('180 deg - 0..1e-6', half_turn_set(rng))):
        ref_h = ref_matrix_from_quat(qs)
        for rep in REPS:
            if rep == 'rodrigues' and name.startswith('180'):
                ok = np.abs(qs[:, 3]) >= 1e-12
                sub = qs[ok]
                ours = err(ours_rep_round_trip(sub, rep), ref_matrix_from_quat(sub))
                rows.append((name + ' (|w|>=1e-12)', rep, ours, None, None))
                continue
            sci = scipy_rep_round_trip(qs, rep)
            t3d = t3d_rep_round_trip(qs, rep)
            rows.append((name, rep, err(ours_rep_round_trip(qs, rep), ref_h),
                         None if sci is None else err(sci, ref_h),
                         None if t3d is None else err(t3d, ref_h)))
        tiny_angles = None
        if name.startswith('tiny'):
            tiny_angles = rng.uniform(-1e-9, 1e-9, (2000, 3))
            worst = {'ours': 0.0, 'scipy': 0.0, 't3d': 0.0}
            for spelling in TF_SPELLINGS:
                a = tiny_angles.copy()
                ref_e = ref_matrix_from_euler(a, spelling)
                worst['ours'] = max(worst['ours'], err(ours_euler_round_trip(a, spelling), ref_e))
                worst['scipy'] = max(worst['scipy'],
                                     err(scipy_euler_round_trip(a, spelling), ref_e))
                worst['t3d'] = max(worst['t3d'], err(t3d_euler_round_trip(a, spelling), ref_e))
            rows.append(('tiny angles ~1e-9', 'euler, all 24', worst['ours'], worst['scipy'],
                         worst['t3d']))

    stamp = datetime.datetime.now(datetime.UTC).isoformat(timespec='seconds')
    print('rot_convert accuracy, %s, worst angle of R_ref^T R in rad (reference in '
          'longdouble), seed %d' % (stamp, args.seed))
    header = ('set', 'representation (round trip)', 'rot_convert', 'scipy', 'transforms3d')
    widths = [max(len(str(r[k])) if k < 2 else 9 for r in rows + [header]) for k in range(5)]
    print('  '.join(h.ljust(w) for h, w in zip(header, widths, strict=True)))
    print('  '.join('-' * w for w in widths))
    for row in rows:
        cells = [row[0], row[1]] + [fmt(v) for v in row[2:]]
        print('  '.join(c.ljust(w) for c, w in zip(cells, widths, strict=True)))
    overall = max(r[2] for r in rows)
    seconds = time.perf_counter() - start
    print('worst rot_convert figure: %.2e   (%.1f s)' % (overall, seconds))
    results = {'date': stamp, 'seed': args.seed, 'n': args.n, 'seconds': round(seconds, 1),
               'machine': _machine(), 'worst': overall,
               'rows': [dict(zip(('set', 'what', 'rot_convert', 'scipy', 'transforms3d'), row,
                                 strict=True)) for row in rows],
               'summary': summary(rows, args.n)}
    print()
    print(markdown(results))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(results, indent=1) + '\n')
        print('wrote %s' % args.json)


#: The docs' table (README's Accuracy section, docs/core.md): label, and which rows it is the
#: worst of (prefixes of the set names above).
SUMMARY = (
    ('{n} random rotations, each representation (euler = `rzxz`)', ('random %.0e',), 'rep'),
    ('{n} random Euler triples in (−π, π), all 24 conventions (e → q → e → R)',
     ('random %.0e',), 'euler'),
    ('{n} random Euler triples in (−4π, 4π), all 24 conventions (e → q → R)',
     ('random %.0e, angles in',), None),
    ('Euler angles all about 1e3, 1e6, 1e16 or 1e300 rad, all 24 conventions (e → q → R)',
     ('angles ~1e3',), None),
    ('0 and 1e-3 … 1e-12 rad from gimbal lock, all 24 conventions', ('lock 0',), None),
    ('middle angle 1e-17 … 1e-11 rad from the lock (the snapped band), all 24 conventions, '
     'q → e → R, single and array path', ('lock sweep',), None),
    ('rotations by 1e-9 and 1e-12 rad, each representation', ('tiny 1e-9',), None),
    ('Euler angles in (−1e-9, 1e-9) rad, all 24 conventions', ('tiny angles',), None),
    ('within 0 … 1e-6 rad of 180 degrees, each representation', ('180 deg',), None),
)


def summary(rows, n):
    """Return the docs' table: [label, rot_convert, scipy, transforms3d] (worst of its rows)."""
    out = []
    for label, prefixes, kind in SUMMARY:
        names = [p % n if '%' in p else p for p in prefixes]
        chosen = [r for r in rows if any(r[0] == name or (r[0].startswith(name) and
                                                          name != 'random %.0e' % n)
                                         for name in names)]
        if kind == 'rep':
            chosen = [r for r in chosen if r[0] == names[0] and not r[1].startswith('euler,')]
        elif kind == 'euler':
            chosen = [r for r in chosen if r[0] == names[0] and r[1].startswith('euler,')]
        cells = [max((r[k] for r in chosen if r[k] is not None), default=None)
                 for k in (2, 3, 4)]
        out.append([label.format(n=_count(n))] + cells)
    return out


def _count(n):
    """Return 1e6 for 1000000 (a power of ten), else the number."""
    exponent = round(math.log10(n)) if n > 0 else 0
    return '1e%d' % exponent if 10 ** exponent == n else str(n)


def markdown(results):
    """Return the docs' Markdown table of a results dict (``--json``'s content)."""
    lines = ['| set | rot_convert | scipy | transforms3d |', '| --- | --- | --- | --- |']
    for label, *cells in results['summary']:
        lines.append('| %s | %s |' % (label, ' | '.join('—' if v is None else '%.2e' % v
                                                        for v in cells)))
    return '\n'.join(lines)


def _machine():
    import platform

    import scipy
    import transforms3d
    cpu = platform.processor() or platform.machine()
    try:
        for line in pathlib.Path('/proc/cpuinfo').read_text().splitlines():
            if line.startswith('model name'):
                cpu = line.split(':', 1)[1].strip()
                break
    except OSError:
        pass
    return {'cpu': cpu, 'python': platform.python_version(), 'numpy': np.__version__,
            'scipy': scipy.__version__, 'transforms3d': transforms3d.__version__,
            'NPY_DISABLE_CPU_FEATURES': __import__('os').environ.get('NPY_DISABLE_CPU_FEATURES',
                                                                     '')}


if __name__ == '__main__':
    main()

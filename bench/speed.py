"""
rot_convert's speed benchmark (issue 6): one command, one table, every figure a side-by-side ratio.

    python bench/speed.py [--json out.json] [--quick] [--only single,arrays,node,memory]

Sections (every number is the median of repeats measured in this one run):

1. single calls, µs per call: rot_convert's ``convert`` against scipy's ``Rotation``,
   transforms3d and Gohlke's ``transformations`` (C extension) doing the same conversion through
   their public API. Each reference gets its fastest natural input (numpy arrays for scipy and
   ``transformations``, lists for transforms3d; wxyz order where the library wants it); that
   reordering is done once, outside the timing. Repeats are interleaved library by library so a
   noisy neighbour hits every library alike.
2. arrays, ns per rotation at 1e3, 1e5 and 1e6 rotations: rot_convert against scipy, under
   both settings of numpy's SIMD dispatch in one run: as the CPU offers it, and again in a child
   process with ``NPY_DISABLE_CPU_FEATURES`` switching numpy's AVX-512 code off (a CPU without
   AVX-512, where numpy's arctan2 is libm's); ``--settings`` picks them. Timed in this
   process's CPU time (``time.process_time``), not wall time: both libraries run on one thread,
   and on a shared machine the time the process waits for a core is not part of either.
3. the node against the bare rclpy relays (``bench/relay.py``), its floors: the node with the
   Euler output against the one-output relay, and with all five outputs against the five-output
   relay (five precomputed messages, header copied); separate processes with the same executor
   and QoS: ping-pong latency, and the highest publish rate at which every message comes out
   within the window (reliable QoS, deep queues). Also the node's CPU time per message (/proc)
   for good and for rejected (NaN) QuaternionStamped, same run.
4. the node's resident memory (psutil RSS) at start and after 100k messages.

``--baseline REV`` also times the single calls of rot_convert at git revision REV (its source
tree, loaded into this process beside the current one), interleaved with the current code: the
before/after of a change in one run.

``--quick`` shrinks every size so a smoke test finishes in well under a minute; its figures are
not meant to be quoted.
"""

import argparse
import datetime
import json
import math
import os
import pathlib
import platform
import statistics
import sys
import time
import timeit

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(REPO / 'rot_convert'))  # the source tree, ahead of any installed copy
sys.path.insert(0, str(HERE))

import numpy as np  # noqa: E402

from rot_convert.testing.samples import random_quaternions  # noqa: E402

SECTIONS = ('single', 'arrays', 'node', 'memory')

# Targets (issue 6).
SINGLE_VS_SCIPY = 10.0      # rot_convert at least this many times faster than scipy
SINGLE_VS_TRANSFORMATIONS = 1.2   # quaternion -> euler: at most this many times transformations
ARRAY_VS_SCIPY = 3.0        # at 1e6 rotations
# Issue 22: quaternion -> euler without AVX-512 (numpy's arctan2 is libm's: ~23 ns per call on
# the AMD EPYC of the issue, three per rotation), at 1e6 and at 1e3 rotations.
EULER_NO_AVX512_VS_SCIPY = 2.0
EULER_NO_AVX512_SMALL_VS_SCIPY = 1.0
SINGLE_VS_BASELINE = 1.05   # --baseline: single calls at most 5 % slower than REV
#: What switches numpy's AVX-512 code off (numpy 2.x feature names).
NO_AVX512 = 'X86_V4 AVX512_ICL AVX512_SPR'
SETTINGS = ('normal', 'no-avx512')
LATENCY_VS_RELAY = 1.1     # node median latency against its floor (the relay with its outputs)
RATE_VS_RELAY = 0.9        # node loss-free rate against its floor
REJECTED_VS_GOOD = 1.0     # node CPU per rejected NaN message against a converted one (issue 13)
MEMORY_GROWTH_MB = 5.0


# --------------------------------------------------------------------------- inputs

def inputs(n, seed=6):
    """N random rotations in every representation the benchmark feeds (float64, xyzw)."""
    from scipy.spatial.transform import Rotation

    q = random_quaternions(n, seed)
    rot = Rotation.from_quat(q)
    mat = rot.as_matrix()
    hom = np.zeros((n, 4, 4))
    hom[:, :3, :3] = mat
    hom[:, 3, 3] = 1.0
    return {
        'quat': q,
        'wxyz': q[:, [3, 0, 1, 2]].copy(),
        'euler_sxyz': rot.as_euler('xyz'),
        'mat9': mat.reshape(n, 9).copy(),
        'mat33': mat,
        'mat44': hom,
        'rotvec': rot.as_rotvec(),
    }


# --------------------------------------------------------------------------- timing

def interleaved(timers, repeats, min_batch_s):
    """
    Time several statements side by side.

    timers: {label: (timeit.Timer, items per execution)}. Each gets a loop count so one batch
    takes about min_batch_s; then every repeat times every label once, in turn. Returns
    {label: [seconds per item, one per repeat]}.
    """
    numbers = {}
    for label, (timer, _) in timers.items():
        timer.timeit(1)  # warm caches, first-call imports
        number = 1
        while True:
            elapsed = timer.timeit(number)
            if elapsed >= min_batch_s or number >= 1 << 20:
                break
            number *= 2 if elapsed <= 0 else max(2, min(10, int(min_batch_s / elapsed) + 1))
        numbers[label] = number
    samples = {label: [] for label in timers}
    for _ in range(repeats):
        for label, (timer, items) in timers.items():
            samples[label].append(timer.timeit(numbers[label]) / (numbers[label] * items))
    return samples


# --------------------------------------------------------------------------- 1. single calls

# Each case: name, rot_convert statement, {reference library: (statement, input key) or None}.
# Statements run inside `for x in X:`; X is a list of inputs of the given key.
SINGLE_CASES = [
    ('quaternion -> euler sxyz',
     ("convert(x, 'quaternion', 'euler', to_convention='sxyz')", 'quat'),
     {'scipy': ("R.from_quat(x).as_euler('xyz')", 'quat'),
      'transforms3d': ("t3e.quat2euler(x, 'sxyz')", 'wxyz'),
      'transformations': ("tr.euler_from_quaternion(x, 'sxyz')", 'wxyz')}),
    ('quaternion -> euler rzxz',
     ("convert(x, 'quaternion', 'euler', to_convention='rzxz')", 'quat'),
     {'scipy': ("R.from_quat(x).as_euler('ZXZ')", 'quat'),
      'transforms3d': ("t3e.quat2euler(x, 'rzxz')", 'wxyz'),
      'transformations': ("tr.euler_from_quaternion(x, 'rzxz')", 'wxyz')}),
    ('euler sxyz -> quaternion',
     ("convert(x, 'euler', 'quaternion', from_convention='sxyz')", 'euler_sxyz'),
     {'scipy': ("R.from_euler('xyz', x).as_quat()", 'euler_sxyz'),
      'transforms3d': ("t3e.euler2quat(x[0], x[1], x[2], 'sxyz')", 'euler_sxyz'),
      'transformations': ("tr.quaternion_from_euler(x[0], x[1], x[2], 'sxyz')", 'euler_sxyz')}),
    ('matrix -> quaternion',
     ("convert(x, 'matrix', 'quaternion')", 'mat9'),
     {'scipy': ('R.from_matrix(x).as_quat()', 'mat33'),
      'transforms3d': ('t3q.mat2quat(x)', 'mat33'),
      'transformations': ('tr.quaternion_from_matrix(x)', 'mat44')}),
    ('quaternion -> matrix',
     ("convert(x, 'quaternion', 'matrix')", 'quat'),
     {'scipy': ('R.from_quat(x).as_matrix()', 'quat'),
      'transforms3d': ('t3q.quat2mat(x)', 'wxyz'),
      'transformations': ('tr.quaternion_matrix(x)', 'wxyz')}),
    ('quaternion -> rotation_vector',
     ("convert(x, 'quaternion', 'rotation_vector')", 'quat'),
     {'scipy': ('R.from_quat(x).as_rotvec()', 'quat'),
      # public API gives (axis, angle); the product is the rotation vector
      'transforms3d': ('v, a = t3q.quat2axangle(x); v * a', 'wxyz'),
      'transformations': None}),
    ('rotation_vector -> quaternion',
     ("convert(x, 'rotation_vector', 'quaternion')", 'rotvec'),
     {'scipy': ('R.from_rotvec(x).as_quat()', 'rotvec'),
      # both take (axis, angle) and normalise the axis themselves
      'transforms3d': ('t3q.axangle2quat(x, math.hypot(x[0], x[1], x[2]))', 'rotvec'),
      'transformations': ('tr.quaternion_about_axis(math.hypot(x[0], x[1], x[2]), x)',
                          'rotvec')}),
    ('quaternion -> rodrigues',
     ("convert(x, 'quaternion', 'rodrigues')", 'quat'),
     {  # no Gibbs vector in scipy: normalise through Rotation, then xyz / w
      'scipy': ('q = R.from_quat(x).as_quat(); q[:3] / q[3]', 'quat'),
      'transforms3d': None,
      'transformations': None}),
]
REFERENCES = ('scipy', 'transforms3d', 'transformations')
# Input type each library gets: its fastest natural one (measured: transforms3d is faster on lists,
# scipy and transformations' C extension on arrays; 3x3 and 4x4 matrices are always arrays).
AS_LIST = {'rot_convert': True, 'scipy': False, 'transforms3d': True, 'transformations': False}


def load_baseline(rev):
    """
    Return convert() of rot_convert at git revision `rev`, loaded beside the current package.

    The revision's source tree is extracted to a temporary folder and imported with the
    current package's modules set aside, then they are put back: the baseline's functions keep
    their own module globals, so both versions run in this one process.
    """
    import subprocess
    import tempfile

    folder = tempfile.mkdtemp(prefix='rot_convert_baseline_')
    archive = subprocess.run(['git', '-C', str(REPO), 'archive', rev, 'rot_convert/rot_convert'],
                             check=True, capture_output=True).stdout
    subprocess.run(['tar', '-x', '-C', folder], input=archive, check=True)
    ours = {k: v for k, v in sys.modules.items() if k.split('.')[0] == 'rot_convert'}
    for name in ours:
        del sys.modules[name]
    sys.path.insert(0, str(pathlib.Path(folder) / 'rot_convert'))
    try:
        import rot_convert as baseline
        convert = baseline.convert
        # Import every hooks module of the baseline now: imported later, on its first use,
        # the registry would find the current package's modules in sys.modules.
        from rot_convert.core import representations
        for name in representations.names():
            representations.hooks(name)
    finally:
        sys.path.pop(0)
        for name in [k for k in sys.modules if k.split('.')[0] == 'rot_convert']:
            del sys.modules[name]
        sys.modules.update(ours)
    return convert


def bench_single(quick, baseline=None):
    from scipy.spatial.transform import Rotation
    import transformations
    import transforms3d.euler
    import transforms3d.quaternions

    from rot_convert import convert

    n = 32 if quick else 256
    data = inputs(n)
    namespace = {'convert': convert, 'R': Rotation, 'tr': transformations, 'math': math,
                 't3e': transforms3d.euler, 't3q': transforms3d.quaternions}
    base_convert = load_baseline(baseline) if baseline else None
    repeats, min_batch = (3, 0.002) if quick else (9, 0.05)
    rows = []
    for name, (rc_stmt, rc_key), refs in SINGLE_CASES:
        timers = {}
        for lib, spec in [('rot_convert', (rc_stmt, rc_key))] + list(refs.items()):
            if spec is None:
                continue
            stmt, key = spec
            arr = data[key]
            as_list = AS_LIST[lib] and (lib == 'rot_convert' or arr.ndim == 2)
            xs = [row.tolist() for row in arr] if as_list else list(arr)
            timers[lib] = (timeit.Timer('for x in X:\n    ' + stmt.replace('; ', '\n    '),
                                        globals={**namespace, 'X': xs}), len(xs))
        if base_convert is not None:
            xs = [row.tolist() for row in data[rc_key]]
            timers['baseline'] = (timeit.Timer('for x in X:\n    ' + rc_stmt,
                                               globals={'convert': base_convert, 'X': xs}),
                                  len(xs))
        samples = interleaved(timers, repeats, min_batch)
        us = {lib: statistics.median(s) * 1e6 for lib, s in samples.items()}
        rows.append({'case': name, 'us_per_call': us, 'baseline': baseline,
                     'na': [lib for lib in REFERENCES if refs.get(lib) is None],
                     'max_abs_diff_vs_scipy': _agree(name, rc_stmt, rc_key, refs, data,
                                                     namespace)})
    return rows


def _agree(name, rc_stmt, rc_key, refs, data, namespace):
    """Largest difference between rot_convert's and scipy's result on the inputs (sign-free)."""
    worst = 0.0
    for i in range(min(16, len(data['quat']))):
        ours = np.asarray(eval(rc_stmt, namespace, {'x': data[rc_key][i].tolist()}), float)
        stmt = refs['scipy'][0]
        local = {'x': data[refs['scipy'][1]][i]}
        if ';' in stmt:
            first, expr = stmt.split('; ')
            exec(first, namespace, local)
            stmt = expr
        theirs = np.asarray(eval(stmt, namespace, local), float).ravel()
        diff = float(np.max(np.abs(ours - theirs)))
        if name.endswith('-> quaternion'):
            diff = min(diff, float(np.max(np.abs(ours + theirs))))
        worst = max(worst, diff)
    return worst


# --------------------------------------------------------------------------- 2. arrays

ARRAY_CASES = [
    ('quaternion -> euler sxyz', "convert(A, 'quaternion', 'euler', to_convention='sxyz')",
     'quat', "R.from_quat(A).as_euler('xyz')", 'quat'),
    ('euler sxyz -> quaternion', "convert(A, 'euler', 'quaternion', from_convention='sxyz')",
     'euler_sxyz', "R.from_euler('xyz', A).as_quat()", 'euler_sxyz'),
    ('matrix -> quaternion', "convert(A, 'matrix', 'quaternion')", 'mat9',
     'R.from_matrix(A).as_quat()', 'mat33'),
    ('quaternion -> rotation_vector', "convert(A, 'quaternion', 'rotation_vector')", 'quat',
     'R.from_quat(A).as_rotvec()', 'quat'),
]


def bench_arrays(quick, settings=SETTINGS):
    """Run the array cases under each setting (the second in a child process); return rows."""
    rows = []
    for setting in settings:
        if setting == 'normal':
            part = _bench_arrays(quick)
        else:
            part = _arrays_child(quick)
        for row in part:
            row['setting'] = setting
        rows.extend(part)
    return rows


def _arrays_child(quick):
    """Run section 2 in a child process with numpy's AVX-512 code switched off."""
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        out = pathlib.Path(folder) / 'arrays.json'
        command = [sys.executable, str(pathlib.Path(__file__).resolve()), '--only', 'arrays',
                   '--settings', 'normal', '--json', str(out)] + (['--quick'] if quick else [])
        env = {**os.environ, 'NPY_DISABLE_CPU_FEATURES': NO_AVX512}
        subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL)
        return json.loads(out.read_text())['arrays']


def _bench_arrays(quick):
    from scipy.spatial.transform import Rotation

    from rot_convert import convert

    sizes = (100, 1000, 10000) if quick else (1000, 100000, 1000000)
    rows = []
    for size in sizes:
        data = inputs(size, seed=size)
        repeats = 3 if quick else (5 if size >= 1000000 else 7)
        min_batch = 0.002 if quick else 0.1
        for name, rc_stmt, rc_key, sp_stmt, sp_key in ARRAY_CASES:
            timers = {  # CPU time of this process (see the module docstring)
                'rot_convert': (timeit.Timer(rc_stmt, timer=time.process_time,
                                             globals={'convert': convert, 'A': data[rc_key]}),
                                size),
                'scipy': (timeit.Timer(sp_stmt, timer=time.process_time,
                                       globals={'R': Rotation, 'A': data[sp_key]}), size),
            }
            samples = interleaved(timers, repeats, min_batch)
            rows.append({'case': name, 'n': size,
                         'ns_per_rotation': {lib: statistics.median(s) * 1e9
                                             for lib, s in samples.items()}})
        del data
    return rows


# --------------------------------------------------------------------------- table

def _fmt(value, digits=3):
    if value is None:
        return '-'
    if isinstance(value, str):
        return value
    if value == 0 or not math.isfinite(value):
        return str(value)
    mag = math.floor(math.log10(abs(value)))
    decimals = max(0, digits - 1 - mag)
    return '%.*f' % (decimals, value)


def _met(ok):
    return '-' if ok is None else ('MET' if ok else 'MISSED')


def _row(section, what, unit, values, ratio='-', target='-', met=None):
    """Return one table row (a dict, also stored in the JSON)."""
    return {'section': section, 'what': what, 'unit': unit, 'values': values, 'ratio': ratio,
            'target': target, 'met': met}


def table_rows(results):
    """Every result as one uniform table row (also stored in the JSON)."""
    rows = []
    for r in results.get('single', []):
        us = r['us_per_call']
        rc = us['rot_convert']
        speedup = us['scipy'] / rc
        vals = {lib: us.get(lib, 'n/a') for lib in ('rot_convert',) + REFERENCES}
        rows.append(_row(section='1 single', what=r['case'], unit='us/call', values=vals,
                         ratio='scipy/rc %sx' % _fmt(speedup), target='>= 10x vs scipy',
                         met=speedup >= SINGLE_VS_SCIPY))
        if 'baseline' in us:
            rel = rc / us['baseline']
            rows.append(_row(section='1 single', what='%s vs git %s (%s us)'
                             % (r['case'], r['baseline'], _fmt(us['baseline'])),
                             unit='us/call', values={'rot_convert': rc},
                             ratio='rc/baseline %sx' % _fmt(rel),
                             target='<= %sx baseline' % _fmt(SINGLE_VS_BASELINE),
                             met=rel <= SINGLE_VS_BASELINE))
        if r['case'].startswith('quaternion -> euler'):
            rel = rc / us['transformations']
            rows.append(_row(section='1 single', what=r['case'], unit='us/call', values={},
                             ratio='rc/transformations %sx' % _fmt(rel),
                             target='<= 1.2x transformations',
                             met=rel <= SINGLE_VS_TRANSFORMATIONS))
    has_avx512 = results.get('meta', {}).get('avx512', True)
    for r in results.get('arrays', []):
        ns = r['ns_per_rotation']
        speedup = ns['scipy'] / ns['rot_convert']
        setting = r.get('setting', 'normal')
        top = max(x['n'] for x in results['arrays'])
        smallest = min(x['n'] for x in results['arrays'])
        goal = _array_goal(r['case'], r['n'], setting, top, smallest, has_avx512)
        tag = ' [no AVX-512]' if setting == 'no-avx512' else ''
        what = '%s  N=%s%s' % (r['case'], _count(r['n']), tag)
        rows.append(_row(section='2 arrays', what=what,
                         unit='ns/rot', values={'rot_convert': ns['rot_convert'],
                                                'scipy': ns['scipy']},
                         ratio='scipy/rc %sx' % _fmt(speedup),
                         target='>= %sx vs scipy' % _fmt(goal) if goal else '-',
                         met=(speedup >= goal) if goal else None))
    for r in results.get('node', []):
        floor = '%d-output relay' % r.get('relay_outputs', 1)
        tag = '[%s] %s vs %s%s' % (r['executor'], r['outputs'], floor,
                                   ' (its euler-pair run)' if r.get('earlier_run') else '')
        # Gated: each node against its own floor, measured side by side with it.
        gated = not r.get('earlier_run')
        node, relay = r['node'], r['relay']
        for key, label in (('latency_median_us', 'latency median'),
                           ('latency_p99_us', 'latency p99')):
            ratio = node[key] / relay[key]
            gate = gated and key == 'latency_median_us'
            rows.append(_row(section='3 node', what='%s %s' % (label, tag), unit='us',
                             values={'rot_convert': node[key], 'relay': relay[key]},
                             ratio='node/relay %sx' % _fmt(ratio),
                             target='<= 1.1x relay' if gate else '-',
                             met=(ratio <= LATENCY_VS_RELAY) if gate else None))
        ratio = node['max_rate_hz'] / relay['max_rate_hz']
        note = ''
        if node.get('driver_limited') or relay.get('driver_limited'):
            note = ' (driver-limited)'
        rows.append(_row(section='3 node', what='max lossless rate %s%s' % (tag, note),
                         unit='msg/s', values={'rot_convert': node['max_rate_hz'],
                                               'relay': relay['max_rate_hz']},
                         ratio='node/relay %sx' % _fmt(ratio),
                         target='>= 0.9x relay' if gated else '-',
                         met=(ratio >= RATE_VS_RELAY) if gated else None))
    for r in results.get('executors', []):
        rows.append(_row(section='3 node', what=r['what'], unit=r['unit'],
                         values={'rot_convert': r.get('node'), 'relay': r.get('relay')},
                         ratio=r['ratio'], target='-', met=None))
    rej = results.get('rejection')
    if rej:
        tag = '[%s] %s msgs at %s Hz' % (rej['executor'], _count(rej['messages_per_kind']),
                                         _fmt(rej['rate_hz']))
        rows.append(_row(section='3 node', what='node CPU/msg, good QuaternionStamped -> 5 '
                         'outputs %s' % tag, unit='us', values={'rot_convert': rej['good_cpu_us']},
                         ratio='-', target='-', met=None))
        ratio = rej['nan_cpu_us'] / rej['good_cpu_us'] if rej['good_cpu_us'] > 0 else math.inf
        rows.append(_row(section='3 node', what='node CPU/msg, NaN QuaternionStamped rejected %s'
                         % tag, unit='us', values={'rot_convert': rej['nan_cpu_us']},
                         ratio='rejected/good %sx' % _fmt(ratio), target='<= 1x good',
                         met=ratio <= REJECTED_VS_GOOD))
    mem = results.get('memory')
    if mem:
        n = _count(mem['messages'])
        rows.append(_row(section='4 memory', what='node RSS at start [%s]' % mem['outputs'],
                         unit='MB', values={'rot_convert': mem['rss_start_mb']}, ratio='-',
                         target='-', met=None))
        rows.append(_row(section='4 memory', what='node RSS after %s msgs' % n, unit='MB',
                         values={'rot_convert': mem['rss_end_mb']}, ratio='-', target='-',
                         met=None))
        growth = mem['rss_end_mb'] - mem['rss_start_mb']
        rows.append(_row(section='4 memory', what='RSS growth over %s msgs (after 1k: %s)'
                         % (n, _fmt(mem['rss_end_mb'] - mem['rss_warm_mb'])), unit='MB',
                         values={'rot_convert': growth}, ratio='-', target='< 5 MB',
                         met=growth < MEMORY_GROWTH_MB))
    return rows


def _array_goal(case, n, setting, top, smallest, has_avx512):
    """Return the scipy/rot_convert target of an array row (issue 22), or None."""
    euler = case.startswith('quaternion -> euler')
    if euler and setting == 'no-avx512':
        if n == top:
            return EULER_NO_AVX512_VS_SCIPY
        return EULER_NO_AVX512_SMALL_VS_SCIPY if n == smallest else None
    if n != top or (euler and not has_avx512):  # without AVX-512 'normal' is the row above
        return None
    return ARRAY_VS_SCIPY


def _count(n):
    return '%de%d' % (n / 10 ** int(math.log10(n)), int(math.log10(n))) if n >= 1000 else str(n)


COLUMNS = ('rot_convert', 'scipy', 'transforms3d', 'transformations', 'relay')


def render(rows):
    header = ['section', 'measurement', 'unit', *COLUMNS, 'ratio', 'target', 'met']
    lines = [header]
    for r in rows:
        lines.append([r['section'], r['what'], r['unit'],
                      *[_fmt(r['values'].get(c)) for c in COLUMNS],
                      r['ratio'], r['target'], _met(r['met'])])
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    out = []
    for k, line in enumerate(lines):
        cells = [c.ljust(w) if i < 3 or i >= len(header) - 3 else c.rjust(w)
                 for i, (c, w) in enumerate(zip(line, widths, strict=True))]
        out.append('  '.join(cells).rstrip())
        if k == 0:
            out.append('  '.join('-' * w for w in widths))
    return '\n'.join(out)


def render_markdown(rows):
    header = ['section', 'measurement', 'unit', *COLUMNS, 'ratio', 'target', 'met']
    out = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    for r in rows:
        cells = [r['section'], r['what'], r['unit'], *[_fmt(r['values'].get(c)) for c in COLUMNS],
                 r['ratio'], r['target'], _met(r['met'])]
        out.append('| ' + ' | '.join(c.replace('|', '/') for c in cells) + ' |')
    return '\n'.join(out)


# --------------------------------------------------------------------------- main

def machine():
    import scipy
    import transformations
    import transforms3d

    return {
        'date': datetime.datetime.now().astimezone().isoformat(timespec='seconds'),
        'cores': os.cpu_count(),
        'cpu': _cpu_name(),
        'python': platform.python_version(),
        'numpy': np.__version__, 'scipy': scipy.__version__,
        'transforms3d': transforms3d.__version__, 'transformations': transformations.__version__,
        'git': _git(),
        'openblas_env': {k: v for k, v in os.environ.items() if k.startswith('OPENBLAS')},
        'avx512': _has_avx512(),
    }


def _has_avx512():
    """Tell whether the CPU has AVX-512 (its flags in /proc/cpuinfo; True if unknown)."""
    try:
        return ' avx512f' in pathlib.Path('/proc/cpuinfo').read_text()
    except OSError:
        return True


def _git():
    import subprocess

    try:
        head = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=REPO, text=True,
                              capture_output=True, timeout=10).stdout.strip()
        dirty = subprocess.run(['git', 'status', '--porcelain', '--', 'rot_convert/rot_convert'],
                               cwd=REPO, text=True, capture_output=True, timeout=10).stdout
    except (OSError, subprocess.SubprocessError):
        return 'unknown'
    return head + (' + uncommitted package changes' if dirty.strip() else '')


def _cpu_name():
    try:
        for line in pathlib.Path('/proc/cpuinfo').read_text().splitlines():
            if line.startswith('model name'):
                return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--json', help='also write every figure to this JSON file')
    parser.add_argument('--quick', action='store_true', help='tiny sizes (smoke test)')
    parser.add_argument('--markdown', help='also write the table as Markdown to this file')
    parser.add_argument('--from-json', help='print the table of an earlier --json run, no run')
    parser.add_argument('--only', default=','.join(SECTIONS),
                        help='comma-separated sections to run (default: all)')
    parser.add_argument('--settings', default=','.join(SETTINGS),
                        help="numpy dispatch settings for section 2: 'normal' and/or "
                        "'no-avx512' (a child process with NPY_DISABLE_CPU_FEATURES='%s')"
                        % NO_AVX512)
    parser.add_argument('--baseline', metavar='REV',
                        help='also time the single calls of rot_convert at git revision REV')
    parser.add_argument('--executors', default='events,single',
                        help="executors for section 3: 'events' (EventsExecutor, the node's "
                        "default) and/or 'single' (SingleThreadedExecutor)")
    args = parser.parse_args(argv)
    only = [s.strip() for s in args.only.split(',') if s.strip()]
    unknown = set(only) - set(SECTIONS)
    if unknown:
        parser.error('unknown section(s): %s' % ', '.join(sorted(unknown)))

    if args.from_json:
        results = json.loads(pathlib.Path(args.from_json).read_text())
        print(render(results['rows']))
        if args.markdown:
            pathlib.Path(args.markdown).write_text(render_markdown(results['rows']) + '\n')
        return 0
    started = time.monotonic()
    results = {'meta': {**machine(), 'quick': args.quick,
                        'command': ' '.join(['python', 'bench/speed.py'] + sys.argv[1:])}}
    if 'single' in only:
        results['single'] = bench_single(args.quick, args.baseline)
    if 'arrays' in only:
        settings = [s.strip() for s in args.settings.split(',') if s.strip()]
        if set(settings) - set(SETTINGS):
            parser.error('unknown setting(s): %s' % args.settings)
        results['arrays'] = bench_arrays(args.quick, settings)
    if 'node' in only or 'memory' in only:
        import rosbench

        executors = [e.strip() for e in args.executors.split(',') if e.strip()]
        results.update(rosbench.run(quick=args.quick, executors=executors,
                                    node='node' in only, memory='memory' in only))
    results['meta']['seconds'] = round(time.monotonic() - started, 1)
    for r in results.get('single', []):
        if r['max_abs_diff_vs_scipy'] > 1e-9:
            results.setdefault('notes', []).append(
                'single %s: rot_convert and scipy disagree by %.3g (not the same conversion?)'
                % (r['case'], r['max_abs_diff_vs_scipy']))
    rows = table_rows(results)
    results['rows'] = rows
    meta = results['meta']
    print('rot_convert speed, %s, git %s, %s cores (%s), Python %s, numpy %s, scipy %s%s'
          % (meta['date'], meta['git'], meta['cores'], meta['cpu'], meta['python'],
             meta['numpy'], meta['scipy'],
             ', QUICK sizes (not for quoting)' if args.quick else ''))
    if meta['openblas_env']:
        print('OPENBLAS settings in effect: %s' % meta['openblas_env'])
    print(render(rows))
    for note in results.get('notes', []):
        print('note: ' + note)
    print('total %.1f s' % meta['seconds'])
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(results, indent=1, default=float))
    if args.markdown:
        pathlib.Path(args.markdown).write_text(render_markdown(rows) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())

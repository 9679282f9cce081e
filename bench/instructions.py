"""
Instructions per single call of rot_convert, this tree against a git revision (valgrind).

    python bench/instructions.py --baseline REV [--reps 10]

One rotation's conversion is deterministic Python, so its cost can be counted rather than timed:
callgrind counts the instructions (Ir) it executes, the same on a loaded machine as on a quiet
one. Each tree (this one's package and REV's, extracted to a temporary folder) is loaded the
same way in a child process under ``valgrind --tool=callgrind``, with every hooks module
imported first; each case runs ``--reps`` x 64 calls inside ``functools.reduce``, which
``--toggle-collect`` and ``--dump-before`` cut into one count per case. Needs valgrind on PATH.
"""

import argparse
import functools
import pathlib
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent
CALLS = 64
CASES = {
    'convert quaternion -> euler sxyz': ("convert(x, 'quaternion', 'euler', to_convention='sxyz')",
                                         'quat'),
    'convert quaternion -> euler rzxz': ("convert(x, 'quaternion', 'euler', to_convention='rzxz')",
                                         'quat'),
    'convert euler sxyz -> quaternion': (
        "convert(x, 'euler', 'quaternion', from_convention='sxyz')", 'euler'),
    'convert matrix -> quaternion': ("convert(x, 'matrix', 'quaternion')", 'mat9'),
    'convert quaternion -> matrix': ("convert(x, 'quaternion', 'matrix')", 'quat'),
    'convert quaternion -> rotation_vector': ("convert(x, 'quaternion', 'rotation_vector')",
                                              'quat'),
    'convert rotation_vector -> quaternion': ("convert(x, 'rotation_vector', 'quaternion')",
                                              'rotvec'),
    'convert quaternion -> rodrigues': ("convert(x, 'quaternion', 'rodrigues')", 'quat'),
    'convert rotation_vector -> euler': ("convert(x, 'rotation_vector', 'euler')", 'rotvec'),
    'to_quaternion euler': ("to_quaternion(x, 'euler')", 'euler'),
    'from_quaternion matrix': ("from_quaternion(x, 'matrix')", 'quat'),
    'from_canonical_quaternion euler': ("from_canonical_quaternion(x, 'euler')", 'unit'),
    'from_canonical_quaternion rotation_vector': (
        "from_canonical_quaternion(x, 'rotation_vector')", 'unit'),
}


def child(folder, reps):
    """Run every case in this process (under callgrind): ``folder`` holds the package."""
    sys.path.insert(0, folder)
    import numpy as np

    from rot_convert.core import conversion, representations

    for name in representations.names():
        representations.hooks(name)
    names = {name: getattr(conversion, name) for name in
             ('convert', 'to_quaternion', 'from_quaternion', 'from_canonical_quaternion')}
    rng = np.random.default_rng(6)
    q = rng.normal(size=(CALLS, 4))
    unit = q / np.linalg.norm(q, axis=1)[:, None]
    unit[unit[:, 3] < 0] *= -1
    convert = names['convert']
    data = {'quat': [row.tolist() for row in q], 'unit': [tuple(row.tolist()) for row in unit]}
    for key, rep in (('euler', 'euler'), ('mat9', 'matrix'), ('rotvec', 'rotation_vector')):
        data[key] = [convert(row, 'quaternion', rep) for row in data['quat']]
    runs = []
    for stmt, key in CASES.values():
        run = eval('lambda X: [%s for x in X]' % stmt, names)  # noqa: S307 - our own text
        run(data[key])  # warm up: the interpreter specialises the code
        runs.append((run, data[key]))
    for run, xs in runs:
        functools.reduce(lambda acc, _, run=run, xs=xs: run(xs) and acc, range(reps), 0)
    functools.reduce(lambda acc, _: acc, [0], 0)  # the last dump boundary


def count(folder, reps):
    """Return {case: Ir per call} of the package in ``folder``."""
    with tempfile.TemporaryDirectory() as out:
        subprocess.run(['valgrind', '--tool=callgrind', '--toggle-collect=functools_reduce',
                        '--dump-before=functools_reduce', '--callgrind-out-file=%s/cg' % out,
                        sys.executable, __file__, '--child', folder, '--reps', str(reps)],
                       check=True, capture_output=True)
        found = {}
        for k, case in enumerate(CASES):  # dump k + 2 holds case k (dump 1: before the first)
            text = pathlib.Path(out, 'cg.%d' % (k + 2)).read_text()
            total = next(line for line in text.splitlines() if line.startswith('summary:'))
            found[case] = int(total.split()[1]) / (reps * CALLS)
        return found


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--baseline', help='git revision to compare with')
    parser.add_argument('--reps', type=int, default=10)
    parser.add_argument('--child', help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        return child(args.child, args.reps)
    ours = count(str(REPO / 'rot_convert'), args.reps)
    theirs = None
    if args.baseline:
        with tempfile.TemporaryDirectory() as folder:
            archive = subprocess.run(['git', '-C', str(REPO), 'archive', args.baseline,
                                      'rot_convert/rot_convert'], check=True,
                                     capture_output=True).stdout
            subprocess.run(['tar', '-x', '-C', folder], input=archive, check=True)
            theirs = count(str(pathlib.Path(folder) / 'rot_convert'), args.reps)
    print('| call | %s (Ir) | this tree (Ir) | ratio |' % (args.baseline or '-'))
    print('| --- | --- | --- | --- |')
    for case, ir in ours.items():
        base = theirs[case] if theirs else None
        before = '-' if base is None else '%.0f' % base
        ratio = '-' if base is None else '%.3f' % (ir / base)
        print('| `%s` | %s | %.0f | %s |' % (case, before, ir, ratio))
    return 0


if __name__ == '__main__':
    sys.exit(main())

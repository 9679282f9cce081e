"""
The representation registry (core/representations.py) is the one source of representation facts.

Two ways: every record is walked and checked against what the core does and what the docs say;
and a throwaway representation (a half rotation vector, v / 2) is registered for one test and
picked up by convert(), the testing samples, the bag's value names, request checks and the docs
check with no other edit, while continuity refuses it loudly, naming what is missing.
"""

import math
import pathlib
import re
import types

import numpy as np
import pytest

import rot_convert as rc
from rot_convert import ConversionError
from rot_convert.bag.blocks import value_names
from rot_convert.core import representations, rotation_vector
from rot_convert.core.representations import Representation
from rot_convert.request import check_request, convert_units
from rot_convert.testing.samples import angle_groups, ANGULAR, IDENTITY, VALUE_COUNT

REPO = pathlib.Path(__file__).resolve().parents[2]
HALF = 'half_rotation_vector'


def _half_hooks():
    """Hooks of a half rotation vector, v / 2, written on the rotation vector's."""
    hooks = types.ModuleType('half_rotation_vector_hooks')

    def to_unit_quaternion(values, conv, degrees):
        x, y, z = values
        return rotation_vector.to_unit_quaternion([2.0 * x, 2.0 * y, 2.0 * z], conv, degrees)

    def from_unit_quaternion(q, conv, degrees):
        return [0.5 * v for v in rotation_vector.from_unit_quaternion(q, conv, degrees)]

    def to_unit_quaternion_rows(arr, conv, degrees):
        return rotation_vector.to_unit_quaternion_rows(2.0 * arr, conv, degrees)

    def from_unit_quaternion_rows(q, conv, degrees):
        return 0.5 * rotation_vector.from_unit_quaternion_rows(q, conv, degrees)

    for hook in (to_unit_quaternion, from_unit_quaternion, to_unit_quaternion_rows,
                 from_unit_quaternion_rows):
        setattr(hooks, hook.__name__, hook)
    return hooks


HALF_RECORD = Representation(
    HALF, ('hx', 'hy', 'hz'), 'hx hy hz (axis * angle / 2; rad or --degrees)', (0.0, 0.0, 0.0),
    _half_hooks(), angles=(0, 1, 2))


@pytest.fixture
def half():
    """Register the half rotation vector for one test, and unregister it after."""
    representations.register(HALF_RECORD)
    try:
        yield HALF_RECORD
    finally:
        representations.unregister(HALF)


def _docs_table_names(path, heading):
    """Return {name: cells} of the first table after ``heading`` in a Markdown file."""
    text = (REPO / path).read_text(encoding='utf-8')
    table = text[text.index(heading):]
    rows = {}
    for line in table.splitlines()[1:]:
        if rows and not line.startswith('|'):
            break
        match = re.match(r'\| `(\w+)` \|(.*)', line)
        if match:
            rows[match.group(1)] = [cell.strip() for cell in match.group(2).split('|')]
    return rows


DOCS_TABLES = (('docs/core.md', '## Representations'), ('README.md', '| representation |'))


def missing_from_docs():
    """Return the registered names that a docs representation table lacks, as 'file: name'."""
    missing = []
    for path, heading in DOCS_TABLES:
        rows = _docs_table_names(path, heading)
        missing += ['%s: %s' % (path, name) for name in representations.names()
                    if name not in rows]
    return missing


def test_builtin_records_are_the_public_representations():
    assert rc.REPRESENTATIONS == tuple(record.name for record in representations.BUILT_IN)
    assert representations.names()[:len(rc.REPRESENTATIONS)] == rc.REPRESENTATIONS


@pytest.mark.parametrize('record', representations.BUILT_IN, ids=lambda r: r.name)
def test_every_record_agrees_with_the_core(record):
    name = record.name
    # The count and the identity: the identity quaternion converts to the record's identity.
    out = rc.convert([0.0, 0.0, 0.0, 1.0], 'quaternion', name)
    assert len(out) == record.count == len(record.identity) == VALUE_COUNT[name]
    assert np.allclose(out, record.identity, atol=1e-15)
    assert np.allclose(rc.convert(list(record.identity), name, 'quaternion'), [0, 0, 0, 1])
    # Angle slots: degrees=True changes exactly them (a rotation by 1 rad about a tilted axis).
    q = [math.sin(0.5) * c for c in (0.6, 0.0, 0.8)] + [math.cos(0.5)]
    rad = np.array(rc.convert(q, 'quaternion', name))
    deg = np.array(rc.convert(q, 'quaternion', name, degrees=True))
    changed = tuple(np.flatnonzero(~np.isclose(rad, deg, rtol=0, atol=1e-12)))
    assert changed == tuple(i for i in record.angles if rad[i] != 0.0)
    assert representations.takes_degrees(name) == bool(record.angles) == (name in ANGULAR)
    # Conventions: only a record that takes one accepts one without an error.
    if record.convention:
        rc.convert(q, 'quaternion', name, to_convention='rzyx')
    assert check_request('quaternion', name, None, None) == (None, None)
    if not record.convention:
        with pytest.raises(ValueError, match='applies only when the output representation'):
            check_request('quaternion', name, None, 'rzyx')
    # Continuity: every built-in representation has a kind and continues its identity.
    assert record.continuity in representations.CONTINUITY_KINDS
    assert np.allclose(rc.continuous([list(record.identity)] * 2, name),
                       [record.identity] * 2)
    # The hooks module is the one named, with the four hooks.
    module = representations.hooks(name)
    assert module.__name__ == 'rot_convert.core.' + name
    # Value names, layouts and the summary come from the record.
    assert len(value_names(name, degrees=True)) == record.count
    assert record.layout.startswith(' '.join(record.names)) or record.convention
    assert representations.describe_output(name).startswith(name)


def test_bag_value_names_from_the_registry():
    assert value_names('euler', 'sxyz', degrees=True) == ('roll_deg', 'pitch_deg', 'yaw_deg')
    assert value_names('euler', 'rzyx') == ('yaw_rad', 'pitch_rad', 'roll_rad')
    assert value_names('euler', 'rzxz') == ('a_z_rad', 'b_x_rad', 'c_z_rad')
    assert value_names('axis_angle', degrees=True) == ('ax', 'ay', 'az', 'angle_deg')
    assert value_names('rotation_vector') == ('vx_rad', 'vy_rad', 'vz_rad')
    assert value_names('quaternion', degrees=True) == ('x', 'y', 'z', 'w')
    assert value_names('matrix')[:2] == ('r00', 'r01')


def test_angle_groups():
    assert angle_groups('axis_angle') == ((0, 3, False), (3, 4, True))
    assert angle_groups('matrix') == ((0, 9, False),)
    assert angle_groups('euler') == ((0, 3, True),)


def test_docs_tables_name_every_record():
    assert missing_from_docs() == []
    # The docs' 'values' column starts with the count; 'degrees=True affects' says whether.
    rows = _docs_table_names('docs/core.md', '## Representations')
    for record in representations.records():
        values, affects = rows[record.name][0], rows[record.name][3]
        assert values.startswith(str(record.count)), (record.name, values)
        assert (affects != 'no') == bool(record.angles), (record.name, affects)


def test_a_registered_representation_is_picked_up(half):
    # convert(): one rotation, a batch, both directions, degrees.
    assert np.allclose(rc.convert([0.0, 0.0, 0.5], HALF, 'rotation_vector'), [0.0, 0.0, 1.0])
    assert np.allclose(rc.convert([[0.0, 0.0, 1.0]], 'rotation_vector', HALF), [[0.0, 0.0, 0.5]])
    assert np.allclose(rc.convert([0.0, 0.0, 45.0], HALF, 'euler', degrees=True), [0, 0, 90.0])
    assert np.allclose(rc.to_quaternion((0.0, 0.0, 0.5), HALF), rc.convert(
        [0.0, 0.0, 1.0], 'rotation_vector', 'quaternion'))
    assert np.allclose(rc.from_quaternion([0.0, 0.0, 0.0, 1.0], HALF), [0.0, 0.0, 0.0])
    # The testing samples, the bag's value names, request checks, the summary text.
    assert VALUE_COUNT[HALF] == 3 and IDENTITY[HALF] == (0.0, 0.0, 0.0) and HALF in ANGULAR
    assert angle_groups(HALF) == ((0, 3, True),)
    assert value_names(HALF, degrees=True) == ('hx_deg', 'hy_deg', 'hz_deg')
    assert representations.layouts()[HALF] == HALF_RECORD.layout
    assert representations.describe_output(HALF, degrees=True) == f'{HALF} (norm in degrees)'
    assert check_request(HALF, 'euler', None, 'rzyx') == (None, 'rzyx')
    assert np.allclose(convert_units([0.0, 0.0, 45.0], HALF, 'euler', input_degrees=True),
                       [0.0, 0.0, math.pi / 2])
    # Continuity has no kind for it: a loud error naming what is missing.
    with pytest.raises(ConversionError, match='has no continuity kind'):
        rc.continuous([[0.0, 0.0, 0.1]], HALF)
    with pytest.raises(ConversionError, match='has no continuity kind'):
        rc.ContinuityState(HALF)
    # The docs tables do not list it: the docs check names the file and the name.
    assert missing_from_docs() == [f'docs/core.md: {HALF}', f'README.md: {HALF}']


def test_the_commands_pick_up_a_registered_representation(half, capsys):
    from rot_convert.commands import convert as convert_command
    from rot_convert.commands.echo import output_description

    # rot-convert: the argument check, the conversion, --list (text and JSON).
    assert convert_command.main([HALF, 'rotation_vector', '0', '0', '0.5']) == 0
    assert [float(v) for v in capsys.readouterr().out.split()] == pytest.approx([0, 0, 1.0])
    assert convert_command.main(['--list']) == 0
    assert re.search(rf'^  {HALF} +{re.escape(HALF_RECORD.layout)}$',
                     capsys.readouterr().out, re.M)
    assert convert_command.main(['--list', '--json']) == 0
    assert f'"{HALF}": "{HALF_RECORD.layout}"' in capsys.readouterr().out
    # rot-convert echo's summary line.
    args = types.SimpleNamespace(to=HALF, to_convention=None, output_degrees=True)
    assert output_description(args) == f'{HALF} (norm in degrees)'


def test_an_unregistered_representation_is_gone():
    representations.register(HALF_RECORD)
    rc.convert([0.0, 0.0, 0.5], HALF, 'quaternion')  # a cached route now names it
    representations.unregister(HALF)
    with pytest.raises(ConversionError, match='unknown representation'):
        rc.convert([0.0, 0.0, 0.5], HALF, 'quaternion')
    assert HALF not in VALUE_COUNT and HALF not in ANGULAR


def test_a_record_with_missing_hooks_fails_loudly():
    hooks = types.SimpleNamespace(to_unit_quaternion=lambda v, c, d: (0.0, 0.0, 0.0, 1.0))
    record = Representation('no_hooks', ('a',), 'a', (0.0,), hooks)
    representations.register(record)
    try:
        with pytest.raises(ConversionError, match='no_hooks.*lacks from_unit_quaternion, '
                           'to_unit_quaternion_rows, from_unit_quaternion_rows'):
            rc.convert([0.0], 'no_hooks', 'quaternion')
    finally:
        representations.unregister('no_hooks')


def test_bad_records_are_refused():
    with pytest.raises(ConversionError, match='already registered'):
        representations.register(representations.BUILT_IN[0])
    with pytest.raises(ConversionError, match='continuity kind'):
        representations.register(Representation('x1', ('a',), 'a', (0.0,), 'm', continuity='?'))
    with pytest.raises(ConversionError, match='do not fit'):
        representations.register(Representation('x2', ('a',), 'a', (0.0, 1.0), 'm'))
    with pytest.raises(ConversionError, match='unknown representation'):
        representations.unregister('x3')
    assert representations.names() == rc.REPRESENTATIONS

"""
The 24 Euler-angle conventions and every spelling rot_convert accepts for them.

Conventions are parsed once into a frozen :class:`Convention` record (a dict lookup, built at
import time) and reused. See the package docstring of :mod:`rot_convert.core` for the general
conventions (active rotations, column vectors, right-handed axes, radians).

Extrinsic ``ijk`` with angles (a, b, c) means R = R_k(c) R_j(b) R_i(a) (fixed axes); intrinsic
``ijk`` means R = R_i(a) R_j(b) R_k(c) (rotating axes). Extrinsic ``ijk`` (a, b, c) is the same
rotation as intrinsic ``kji`` (c, b, a); internally every convention is stored in its intrinsic
form plus a flag saying whether the first and third angle must be swapped.

Accepted spellings (all meaning the same 24 conventions):

- transforms3d / tf_transformations: ``sxyz`` (``s`` = static = extrinsic), ``rzyx``
  (``r`` = rotating = intrinsic);
- scipy: ``xyz`` (lowercase = extrinsic), ``ZYX`` (uppercase = intrinsic); mixed case is an error;
- aliases: ``rpy`` = ``sxyz`` (ROS roll, pitch, yaw; REP 103), ``ypr`` = ``rzyx``.

"""

from dataclasses import dataclass, field

from rot_convert.core.errors import ConversionError, describe

#: The six Tait-Bryan and six proper Euler axis sequences.
SEQUENCES = (
    'xyz', 'xzy', 'yxz', 'yzx', 'zxy', 'zyx',
    'xyx', 'xzx', 'yxy', 'yzy', 'zxz', 'zyz',
)

#: Spelling used when no convention is given: ROS roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll).
DEFAULT_CONVENTION = 'sxyz'

_AXIS = {'x': 0, 'y': 1, 'z': 2}


@dataclass(frozen=True, slots=True)
class Convention:
    """
    One of the 24 Euler conventions, parsed and validated.

    Attributes
    ----------
    name : str
        Canonical transforms3d spelling, e.g. ``'sxyz'`` or ``'rzyx'``.
    scipy : str
        The same convention in scipy's spelling, e.g. ``'xyz'`` or ``'ZYX'``.
    extrinsic : bool
        True for static (fixed) axes.
    proper : bool
        True for proper Euler (first axis == third axis), False for Tait-Bryan.
    i, j, k : int
        Axis indices (0 = x, 1 = y, 2 = z) of the equivalent *intrinsic* sequence; for an
        extrinsic convention this is the named sequence reversed.
    m : int
        The axis not among (i, j); for Tait-Bryan it equals k.
    eps : float
        Sign (+1.0 or -1.0) of the permutation (i, j, m) of (0, 1, 2).
    index : int
        Position 0..23 in the table; indexes per-convention function tables.
    parts : tuple
        (proper, extrinsic, i, j, m, eps), unpacked in one step by the single-rotation code.

    """

    name: str
    scipy: str
    extrinsic: bool
    proper: bool
    i: int
    j: int
    k: int
    m: int
    eps: float
    index: int = field(default=0, repr=False, compare=False)
    parts: tuple = field(default=(), repr=False, compare=False)


def _build():
    table = {}
    count = 0
    for seq in SEQUENCES:
        for extrinsic in (True, False):
            axes = [_AXIS[ch] for ch in seq]
            if extrinsic:
                axes.reverse()
            i, j, k = axes
            m = 3 - i - j
            conv = Convention(
                name=('s' if extrinsic else 'r') + seq,
                scipy=seq if extrinsic else seq.upper(),
                extrinsic=extrinsic,
                proper=(i == k),
                i=i, j=j, k=k, m=m,
                eps=1.0 if (j - i) % 3 == 1 else -1.0,
                index=count,
            )
            count += 1
            object.__setattr__(conv, 'parts', (conv.proper, extrinsic, i, j, m, conv.eps))
            table[conv.name] = conv
            table[conv.scipy] = conv
    table['rpy'] = table['sxyz']
    table['ypr'] = table['rzyx']
    return table


_TABLE = _build()

#: Every accepted spelling: 24 transforms3d style, 24 scipy style, and the aliases.
CONVENTIONS = tuple(_TABLE)

#: Spelling -> record, for every accepted spelling and for None and '' (the default): the one
#: lookup behind parse_convention() and convert().
BY_SPELLING = dict(_TABLE)
BY_SPELLING[None] = BY_SPELLING[''] = _TABLE[DEFAULT_CONVENTION]

#: The 24 records, in index order.
RECORDS = tuple(sorted(set(_TABLE.values()), key=lambda conv: conv.index))


def parse_convention(spelling):
    """
    Parse a convention spelling into a :class:`Convention` record.

    Parameters
    ----------
    spelling : str or None
        Any entry of :data:`CONVENTIONS`. ``None`` or ``''`` means :data:`DEFAULT_CONVENTION`.

    Returns
    -------
    Convention
        The cached, frozen record (the same object for every spelling of one convention).

    Raises
    ------
    ConversionError
        If the spelling is not accepted; the message lists the accepted spellings.

    Examples
    --------
    >>> parse_convention('rpy').name, parse_convention('ZYX') is parse_convention('rzyx')
    ('sxyz', True)

    """
    try:
        return BY_SPELLING[spelling]
    except Exception:  # noqa: BLE001 - unknown, unhashable or hostile: all refused below
        pass
    raise ConversionError('unknown Euler convention %s; accepted: %s'
                          % (describe(spelling), ', '.join(CONVENTIONS)))

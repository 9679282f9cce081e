"""
The ROS-free rotation core of rot_convert.

Conventions (stated once here, referred to everywhere else):

- rotations are *active*: R maps a vector's coordinates to the rotated vector's coordinates in
  the same frame, v' = R v, with column vectors and the matrix on the left;
- axes are right-handed, a positive angle turns counter-clockwise looking down the axis;
- angles are radians unless ``degrees=True`` is passed;
- quaternions are ordered **(x, y, z, w)** (geometry_msgs order) everywhere; rot_convert never
  reorders them;
- matrices are given as 9 values in row-major order (3x3) or, for transforms, 4x4 arrays.

Representations (:data:`REPRESENTATIONS`): ``quaternion`` [x, y, z, w]; ``matrix`` 9 values;
``euler`` [a, b, c] in the order the convention names them; ``rodrigues`` n tan(theta/2);
``rotation_vector`` n theta; ``mrp`` n tan(theta/4); ``axis_angle`` [ax, ay, az, angle].

One rotation and a batch evaluate the same expressions in the same order, so they agree bit for
bit where numpy's ``arctan2`` and ``arctan`` are libm's, and within 4 ulp of max(the row's
largest |component|, pi) (180 in degrees, 1 for unitless values) where they are numpy's own SIMD
code (AVX-512 CPUs, one ulp off on some arguments); near gimbal lock too.

Naming scheme (followed by every module of this package):

- **Public** are exactly the names in ``rot_convert.__all__``, re-exported below: :func:`convert`,
  ``to_quaternion``/``from_quaternion``, and functions named ``<object>_<operation>`` after the
  object they take and return:

  - ``quaternion_multiply``, ``quaternion_inverse``, ``quaternion_apply``,
    ``quaternion_slerp``, ``quaternion_angle`` (single quaternions [x, y, z, w]);
  - ``matrix_nearest_rotation`` (3x3, explicit repair of a nearly orthonormal matrix);
  - ``transform_from_rt``, ``transform_to_rt``, ``transform_from_pose``, ``transform_to_pose``,
    ``transform_multiply``, ``transform_inverse``, ``transform_apply`` (4x4 homogeneous);
  - ``cayley_from_skew``, ``cayley_to_skew`` (n x n Cayley's formula);
  - ``euler_second_solution``, ``is_gimbal_lock``, ``parse_convention``;

  constants are UPPER_CASE (``GIMBAL_LOCK_TOLERANCE``, ...).
- **Modules** are named after what they hold: one per representation, named exactly like it
  (``quaternion``, ``matrix``, ``euler``, ``rodrigues``, ``rotation_vector``, ``mrp``,
  ``axis_angle``), and ``conventions``, ``conversion`` (the hub behind convert), ``ops``,
  ``transform``, ``cayley``, ``angles`` (degrees and radians: the only ``D2R``/``R2D``),
  ``inputs`` (what counts as a number, flags), ``errors``, ``representations`` (the registry:
  one record per representation, from which every table of representation facts is derived);
  ``euler_generated`` is written by ``euler_generator``.
- **Hooks**: every representation module defines the same four functions, which only the hub
  calls: ``to_unit_quaternion(values, conv, degrees)`` and ``from_unit_quaternion(q, conv,
  degrees)`` for one rotation (pure :mod:`math`; the hub hands them plain finite floats, of the
  right count, and they check nothing of that themselves; a module whose own checks refuse
  non-finite input says ``REFUSES_NON_FINITE = True``, and is then given plain floats that may
  be nan or inf), ``to_unit_quaternion_rows`` and
  ``from_unit_quaternion_rows`` for (N, k) arrays. ``_rows`` always means "the same, for an
  (N, k) array".
- **Internal but shared** names have no underscore and live in the module of the thing they are
  about (``quaternion.canonical``, ``quaternion.sin_half``, ``inputs.clean``,
  ``errors.describe``, ``conversion.from_canonical_quaternion``); they are not API. A
  **leading underscore** means "used only inside this module".

Every bad input raises :class:`ConversionError` (a ValueError) naming the problem, and every
result of every public function is finite.

"""

from rot_convert.core.cayley import cayley_from_skew, cayley_to_skew, SKEW_TOLERANCE
from rot_convert.core.continuity import ContinuityState, continuous
from rot_convert.core.conventions import (
    Convention,
    CONVENTIONS,
    DEFAULT_CONVENTION,
    parse_convention,
)
from rot_convert.core.conversion import (
    convert,
    from_quaternion,
    REPRESENTATIONS,
    to_quaternion,
)
from rot_convert.core.errors import ConversionError
from rot_convert.core.euler import (
    euler_second_solution,
    GIMBAL_LOCK_TOLERANCE,
    is_gimbal_lock,
)
from rot_convert.core.matrix import ORTHONORMAL_TOLERANCE
from rot_convert.core.ops import (
    matrix_nearest_rotation,
    quaternion_angle,
    quaternion_apply,
    quaternion_inverse,
    quaternion_multiply,
    quaternion_slerp,
)
from rot_convert.core.rodrigues import GIBBS_180_TOLERANCE
from rot_convert.core.transform import (
    transform_apply,
    transform_from_pose,
    transform_from_rt,
    transform_inverse,
    transform_multiply,
    transform_to_pose,
    transform_to_rt,
)

__all__ = [
    'CONVENTIONS',
    'ContinuityState',
    'Convention',
    'ConversionError',
    'DEFAULT_CONVENTION',
    'GIBBS_180_TOLERANCE',
    'GIMBAL_LOCK_TOLERANCE',
    'ORTHONORMAL_TOLERANCE',
    'REPRESENTATIONS',
    'SKEW_TOLERANCE',
    'cayley_from_skew',
    'cayley_to_skew',
    'continuous',
    'matrix_nearest_rotation',
    'quaternion_angle',
    'quaternion_apply',
    'quaternion_inverse',
    'quaternion_multiply',
    'quaternion_slerp',
    'transform_apply',
    'transform_from_pose',
    'transform_from_rt',
    'transform_inverse',
    'transform_multiply',
    'transform_to_pose',
    'transform_to_rt',
    'convert',
    'euler_second_solution',
    'from_quaternion',
    'is_gimbal_lock',
    'parse_convention',
    'to_quaternion',
]

"""
The ROS-free rotation core of rot_convert.

Conventions (stated once here, referred to everywhere else):

- rotations are *active*: R maps a vector's coordinates to the rotated vector's coordinates in
  the same frame, v' = R v, with column vectors and the matrix on the left;
- axes are right-handed, a positive angle turns counter-clockwise looking down the axis;
- angles are radians unless ``degrees=True`` is passed;
- quaternions are ordered **(x, y, z, w)** (geometry_msgs order) everywhere; the single place that
  reorders to or from (w, x, y, z) is :func:`rot_convert.core.quaternion.xyzw_from_wxyz` /
  :func:`~rot_convert.core.quaternion.wxyz_from_xyzw`;
- matrices are given as 9 values in row-major order (3x3) or, for transforms, 4x4 arrays.

Representations (:data:`REPRESENTATIONS`): ``quaternion`` [x, y, z, w]; ``matrix`` 9 values;
``euler`` [a, b, c] in the order the convention names them; ``rodrigues`` n tan(theta/2);
``rotation_vector`` n theta; ``mrp`` n tan(theta/4); ``axis_angle`` [ax, ay, az, angle].

Naming scheme of the functions beyond :func:`convert`: ``<object>_<operation>``, where the object
is what the function takes and returns:

- ``quaternion_multiply``, ``quaternion_inverse``, ``quaternion_apply``,
  ``quaternion_slerp``, ``quaternion_angle`` (single quaternions [x, y, z, w]);
- ``matrix_nearest_rotation`` (3x3, explicit repair of a nearly orthonormal matrix);
- ``transform_from_rt``, ``transform_to_rt``, ``transform_from_pose``, ``transform_to_pose``,
  ``transform_multiply``, ``transform_inverse``, ``transform_apply`` (4x4 homogeneous);
- ``cayley_from_skew``, ``cayley_to_skew`` (n x n Cayley's formula).

Every bad input raises :class:`ConversionError` (a ValueError) naming the problem.

"""

from rot_convert.core.cayley import SKEW_TOLERANCE, cayley_from_skew, cayley_to_skew
from rot_convert.core.continuity import ContinuityState, continuous
from rot_convert.core.conventions import (
    CONVENTIONS,
    DEFAULT_CONVENTION,
    Convention,
    parse_convention,
)
from rot_convert.core.convert import (
    REPRESENTATIONS,
    convert,
    from_quaternion,
    to_quaternion,
)
from rot_convert.core.errors import ConversionError
from rot_convert.core.euler import (
    GIMBAL_LOCK_TOLERANCE,
    euler_second_solution,
    is_gimbal_lock,
)
from rot_convert.core.gibbs import GIBBS_180_TOLERANCE
from rot_convert.core.matrix import ORTHONORMAL_TOLERANCE
from rot_convert.core.ops import (
    matrix_nearest_rotation,
    quaternion_angle,
    quaternion_apply,
    quaternion_inverse,
    quaternion_multiply,
    quaternion_slerp,
)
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

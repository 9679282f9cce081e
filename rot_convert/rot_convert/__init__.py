"""
rot_convert: convert 3-D rotation representations (ROS 2 package).

The math lives in :mod:`rot_convert.core` (no ROS imports); its docstring states the conventions.
Importing this package never imports rclpy.

The public names below are those of :mod:`rot_convert.core`, loaded on first use (PEP 562):
``import rot_convert`` itself imports only the standard library, so the command-line tools and
the node install their signal handlers before numpy is imported (a Ctrl-C during that import is
then a clean stop). ``from rot_convert import convert`` and ``from rot_convert import *`` load
the core as usual.

"""

#: The public API, the same list as ``rot_convert.core.__all__`` (a test checks they agree).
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


def __getattr__(name):
    """
    Load the core on first use of a public name (or of ``core``) and return it.

    All public names are bound here at once, so this runs only once.
    """
    if name not in __all__ and name != 'core':
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    import importlib

    core = importlib.import_module('rot_convert.core')
    namespace = globals()
    for public in __all__:
        namespace[public] = getattr(core, public)
    namespace['core'] = core
    return namespace[name]


def __dir__():
    """Return the module's names, the public ones included before they are loaded."""
    return sorted(set(globals()) | set(__all__))

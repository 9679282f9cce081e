"""
rot_convert: convert 3-D rotation representations (ROS 2 package).

The math lives in :mod:`rot_convert.core` (no ROS imports); its docstring states the conventions.
Importing this package never imports rclpy.

The public names are those of :mod:`rot_convert.core`, loaded on first use (PEP 562):
``import rot_convert`` itself imports only the standard library, so the command-line tools and
the node install their signal handlers before numpy is imported (a Ctrl-C during that import is
then a clean stop; rot_convert/startup.py tells the whole start-up). ``from rot_convert import
convert`` and ``from rot_convert import *`` load the core as usual. Their one list is
``rot_convert.core.__all__``; static tools (type checkers, jump-to-definition) find them through
the ``if TYPE_CHECKING:`` imports.

"""

#: As typing.TYPE_CHECKING, without importing typing at start-up (before the signal handlers);
#: type checkers (mypy, pyright) take a name TYPE_CHECKING as true.
TYPE_CHECKING = False

if TYPE_CHECKING:  # never run: static tools read the public names from the core's __all__
    from rot_convert.core import *  # noqa: F401,F403
    from rot_convert.core import __all__  # noqa: F401


def __getattr__(name):
    """
    Load the core on first use of a public name, of ``__all__`` or of ``core``; return it.

    The public names are those of ``rot_convert.core.__all__``, the one list of them; all are
    bound here at once, so this runs only once. Other names starting with ``_`` are refused
    without loading the core.
    """
    if name.startswith('_') and name != '__all__':
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    import importlib

    core = importlib.import_module('rot_convert.core')
    if name not in core.__all__ and name not in ('core', '__all__'):
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    namespace = globals()
    for public in core.__all__:
        namespace[public] = getattr(core, public)
    namespace['__all__'] = core.__all__
    namespace['core'] = core
    return namespace[name]


def __dir__():
    """Return the module's names, the public ones included before the core is loaded."""
    return sorted(set(globals()) | set(_public_names()))


def _public_names():
    """Return ``rot_convert.core.__all__``; before the core is loaded, read from its source."""
    namespace = globals()
    if 'core' in namespace:  # bound by __getattr__
        return namespace['core'].__all__
    import ast
    import pathlib

    source = pathlib.Path(__file__).with_name('core') / '__init__.py'
    for node in ast.parse(source.read_text(encoding='utf-8')).body:
        if isinstance(node, ast.Assign) and any(
                isinstance(target, ast.Name) and target.id == '__all__'
                for target in node.targets):
            return ast.literal_eval(node.value)
    return []

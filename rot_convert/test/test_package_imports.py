"""
The modules of the rot_convert package import each other without cycles.

Read from the source (``ast``, nothing is imported): every ``import rot_convert...`` and ``from
rot_convert... import ...`` of every module, at module level and inside functions alike (a
function-level import is a cycle waiting for the first call), and ``importlib.import_module``
with a literal name. ``from P import name`` counts as an import of the module ``P.name`` when
that is a module, else of ``P``. Not counted: imports under ``if TYPE_CHECKING:`` (never run),
and a module's import of its own parent packages, which Python imports before the module anyway.
"""

import ast
import pathlib

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / 'rot_convert'
ROOT = 'rot_convert'


def _modules():
    """Return {module name: file} of every module of the package."""
    found = {}
    for path in sorted(PACKAGE.rglob('*.py')):
        parts = (ROOT,) + path.relative_to(PACKAGE).with_suffix('').parts
        if parts[-1] == '__init__':
            parts = parts[:-1]
        found['.'.join(parts)] = path
    return found


def _is_type_checking(node):
    """Return whether `node` is an ``if TYPE_CHECKING:`` (or ``typing.TYPE_CHECKING``) block."""
    if not isinstance(node, ast.If):
        return False
    test = node.test
    return ((isinstance(test, ast.Name) and test.id == 'TYPE_CHECKING')
            or (isinstance(test, ast.Attribute) and test.attr == 'TYPE_CHECKING'))


def _imported_names(tree, module, is_package):
    """Yield the rot_convert module names `tree` imports (see the module docstring)."""
    nodes = [tree]
    while nodes:
        node = nodes.pop()
        if _is_type_checking(node):
            nodes.extend(node.orelse)
            continue
        nodes.extend(ast.iter_child_nodes(node))
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, ()
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                package = module.split('.') if is_package else module.split('.')[:-1]
                package = package[:len(package) - node.level + 1]
                base = '.'.join(package + ([base] if base else []))
            yield base, tuple(alias.name for alias in node.names)
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr == 'import_module' and node.args
              and isinstance(node.args[0], ast.Constant)):
            yield node.args[0].value, ()


def import_graph():
    """Return {module: set of the package's modules it imports}."""
    modules = _modules()
    graph = {}
    for module, path in modules.items():
        edges = set()
        tree = ast.parse(path.read_text(), str(path))
        for base, names in _imported_names(tree, module, path.name == '__init__.py'):
            if base != ROOT and not base.startswith(ROOT + '.'):
                continue
            targets = [f'{base}.{n}' for n in names if f'{base}.{n}' in modules] or [base]
            for target in targets:
                if target in modules and not module.startswith(target + '.') \
                        and target != module:
                    edges.add(target)
        graph[module] = edges
    return graph


def find_cycle(graph):
    """Return one import cycle of `graph` as a list of modules (first == last), or None."""
    state = {}  # module -> 'open' while on the path, 'done' once all below it are checked
    for start in sorted(graph):
        if start in state:
            continue
        path = [start]
        stack = [iter(sorted(graph[start]))]
        state[start] = 'open'
        while stack:
            target = next(stack[-1], None)
            if target is None:
                state[path.pop()] = 'done'
                stack.pop()
            elif state.get(target) == 'open':
                return path[path.index(target):] + [target]
            elif target not in state:
                state[target] = 'open'
                path.append(target)
                stack.append(iter(sorted(graph.get(target, ()))))
    return None


def test_the_package_has_no_import_cycle():
    graph = import_graph()
    cycle = find_cycle(graph)
    assert cycle is None, 'import cycle: ' + ' -> '.join(cycle)


def test_the_graph_sees_module_and_function_level_imports():
    graph = import_graph()
    assert 'rot_convert.ros.lifecycle' in graph['rot_convert.ros.node']  # module level
    assert 'rot_convert.ros.node' in graph['rot_convert.ros.entry_points']  # in a function
    assert 'rot_convert.commands.echo' in graph['rot_convert.cli']  # in a function
    assert 'rot_convert.commands.toolkit' in graph['rot_convert.bag.command']  # from P import
    assert 'rot_convert.core' in graph['rot_convert']  # importlib.import_module
    assert 'rot_convert.core' not in graph['rot_convert.core.euler']  # its own package


def test_a_cycle_is_found():
    assert find_cycle({'a': {'b'}, 'b': {'c'}, 'c': {'a'}}) == ['a', 'b', 'c', 'a']
    assert find_cycle({'a': {'b', 'c'}, 'b': {'c'}, 'c': set()}) is None
    assert find_cycle({'a': {'a'}}) == ['a', 'a']


def test_the_public_names_have_one_list():
    # rot_convert/__init__.py keeps no copy of the core's __all__; static tools follow its
    # TYPE_CHECKING imports to rot_convert.core (its behaviour: test_core_lazy_import.py).
    tree = ast.parse((PACKAGE / '__init__.py').read_text())
    assigned = {target.id for node in ast.walk(tree) if isinstance(node, ast.Assign)
                for target in node.targets if isinstance(target, ast.Name)}
    assert '__all__' not in assigned
    blocks = [node for node in tree.body if _is_type_checking(node)]
    imported = {(node.module, alias.name) for block in blocks for node in ast.walk(block)
                if isinstance(node, ast.ImportFrom) for alias in node.names}
    assert imported == {('rot_convert.core', '*'), ('rot_convert.core', '__all__')}

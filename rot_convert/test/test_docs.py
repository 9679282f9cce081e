"""
The examples in README.md and docs/*.md work as shown.

Shell examples survive copy and paste into bash. Bash expands an unquoted `~` at the start of a
word to $HOME, so `ros2 run rot_convert converter --ros-args -r ~/in/imu:=/imu/data` hands the
node `-r /home/me/in/imu:=/imu/data`, a remap that matches no topic; private names must be
quoted: `-r '~/in/imu:=/imu/data'`. Every command of the bash, sh, console and unlabelled blocks
(console: the `$ ` lines), and every inline code span that is a ROS command, is checked: no
unquoted `~` at the start of a word (or after `name=`, where bash expands it too) in the
argument of `-r` / `--remap`, nor anywhere in a ROS command (`ros2 ...`, anything with
`--ros-args`).

Examples run, and show what they print:

- console blocks: each `$ COMMAND` runs in bash, in a fresh temporary folder, with `rot-convert`
  on the PATH (the source tree's); what it writes to stdout and stderr must be the lines shown
  below it, up to the next `$ ` line (trailing blank lines and spaces ignored; a line `...`
  stands for any number of lines; a command line ending in a backslash continues on the next line).
  `$ cat FILE` of a FILE that does not exist yet creates it
  with the lines shown, so an example can show its input file.
- python blocks with `>>>` prompts run under doctest (ELLIPSIS, NORMALIZE_WHITESPACE).
- other python blocks run as a script in a fresh interpreter and must succeed; each
  `print(...)  # SHOWN` line must print SHOWN, and every print must show its output so.

A marker comment on the line just before a block's opening fence changes that:

    <!-- docs-test: skip, REASON -->   not run: a synopsis, or a command that needs a running
                                      ROS graph; such blocks are listed in NOT_RUN below
    <!-- docs-test: with-node -->      run while a converter node (`python -m rot_convert`) runs

Other helpers keep adding text; NOT_RUN is the explicit, short list of what is not run.
"""

import dataclasses
import doctest
import os
import pathlib
import re
import subprocess
import sys
import textwrap
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
PACKAGE_SOURCE = REPO / 'rot_convert'
SHELL_LANGS = {'bash', 'sh', 'shell', 'console', ''}
# (file, first line of the block) of every block marked `docs-test: skip`.
NOT_RUN = {
    ('docs/cli.md', '$ scripts/demo                      # until Ctrl-C'),
    ('docs/cli.md', 'import glob'),  # convert_bag on a Dask cluster: test_bag_dask.py runs it
    ('docs/core.md', 'convert(values, from_repr, to_repr, *, from_convention=None, '
                     'to_convention=None, degrees=False)'),
}
TIMEOUT = 60.0
_SPLIT = re.compile(r'(?:&&|\|\||[;|])')

_FENCE = re.compile(
    r'^(?:<!-- docs-test: (?P<marker>[^>]*?) -->\n)?(?P<indent>[ \t]*)```(?P<lang>[\w+-]*)'
    r'[^\n]*\n(?P<body>.*?)^(?P=indent)```[ \t]*$', re.M | re.S)
_INLINE = re.compile(r'(?<!`)`([^`\n]+)`(?!`)')


@dataclasses.dataclass(frozen=True)
class Block:
    """One fenced code block: where it is, its language, marker (or '') and text."""

    path: pathlib.Path
    line: int
    lang: str
    marker: str
    text: str

    @property
    def where(self):
        return f'{self.path.relative_to(REPO)}:{self.line}'

    @property
    def first_line(self):
        return self.text.strip().splitlines()[0] if self.text.strip() else ''


def doc_files():
    """Return the Markdown files whose examples are checked."""
    files = [REPO / 'README.md', REPO / 'rot_convert' / 'README.md']
    files += sorted((REPO / 'docs').glob('*.md'))
    return [f for f in files if f.is_file()]


def blocks(path):
    """Return the fenced code blocks of the Markdown file at `path`."""
    text = path.read_text()
    found = []
    for match in _FENCE.finditer(text):
        line = text.count('\n', 0, match.start('indent')) + 1
        indent = len(match.group('indent'))
        body = '\n'.join(row[indent:] for row in match.group('body').splitlines())
        found.append(Block(path, line, match.group('lang'), match.group('marker') or '', body))
    return found


def inline_code(path):
    """Return (line, code) of the inline code spans outside fenced blocks."""
    text = path.read_text()
    prose = _FENCE.sub(lambda m: '\n' * m.group(0).count('\n'), text)
    return [(prose.count('\n', 0, m.start()) + 1, m.group(1)) for m in _INLINE.finditer(prose)]


def _words(command):
    """Split a command line as bash does; return [(word, unquoted tilde at word start)]."""
    words, current, flagged = [], '', False
    quote, escaped, start = None, False, True
    for char in command:
        if escaped:
            current, escaped, start = current + char, False, False
        elif quote:
            current += char
            quote = None if char == quote else quote
            start = False
        elif char == '\\':
            current, escaped = current + char, True
        elif char in '\'"':
            current, quote, start = current + char, char, False
        elif char.isspace():
            if current:
                words.append((current, flagged))
            current, flagged, start = '', False, True
        else:
            if char == '~' and (start or re.fullmatch(r'[A-Za-z_]\w*=', current)):
                flagged = True
            current, start = current + char, False
    if current:
        words.append((current, flagged))
    return words


def _commands(block):
    """Return the command lines of a shell block, continuation lines joined."""
    lines = block.text.splitlines()
    if block.lang == 'console':
        lines = '\n'.join(command for command, _ in _console_steps(block.text)).splitlines()
    joined, pending = [], ''
    for line in lines:
        if line.lstrip().startswith('#') and not pending:
            continue
        if line.endswith('\\'):
            pending += line[:-1] + ' '
            continue
        joined.append(pending + line)
        pending = ''
    return joined + ([pending] if pending else [])


def _strip_comment(command):
    words = []
    for word, flagged in _words(command):
        if word.startswith('#'):
            break
        words.append((word, flagged))
    return words


def problems_in(command):
    """Return what is wrong with the quoting of `~` in one command line."""
    found = []
    for part in _SPLIT.split(command):
        words = _strip_comment(part)
        names = [w for w, _ in words]
        ros = bool(names) and (names[0] == 'ros2' or '--ros-args' in names)
        for i, (word, flagged) in enumerate(words):
            remap = i > 0 and names[i - 1] in ('-r', '--remap')
            if flagged and (ros or remap):
                found.append(f"unquoted ~ in {word!r}: bash makes it $HOME; write '{word}'")
    return found


def test_the_check_catches_the_bash_trap():
    assert problems_in('ros2 run rot_convert converter --ros-args -r ~/in/imu:=/imu/data')
    assert problems_in('python -m rot_convert --ros-args -r ~/in/imu:=/imu/data')
    assert problems_in('ros2 topic echo ~/out/euler')
    assert problems_in('x --ros-args -r a:=b -p value:=1 -r ~/in/pose:=/p')
    assert not problems_in("ros2 run rot_convert converter --ros-args -r '~/in/imu:=/imu/data'")
    assert not problems_in('ros2 run rot_convert converter --ros-args -r "~/in/imu:=/imu/data"')
    assert not problems_in(r'ros2 run rot_convert converter --ros-args -r \~/in/imu:=/imu/data')
    assert not problems_in('mkdir -p ~/ws/src && cd ~/ws/src')
    assert not problems_in('ros2 run rot_convert converter  # ~/in/imu is private')


@pytest.mark.parametrize('path', doc_files(), ids=lambda p: p.name)
def test_shell_blocks_quote_private_names(path):
    found = []
    for block in blocks(path):
        if block.lang in SHELL_LANGS:
            for command in _commands(block):
                found += [f'{block.where}: {p}\n    {command}' for p in problems_in(command)]
    assert not found, '\n'.join(found)


@pytest.mark.parametrize('path', doc_files(), ids=lambda p: p.name)
def test_inline_ros_commands_quote_private_names(path):
    found = []
    for line, code in inline_code(path):
        if code.startswith(('ros2 ', '-r ', '--ros-args')) or '--ros-args' in code:
            prefix = '' if code.startswith('ros2 ') else 'ros2 run x y --ros-args '
            found += [f'{path.name}:{line}: {p}\n    {code}' for p in problems_in(prefix + code)]
    assert not found, '\n'.join(found)


# -- The examples run and show what they print. --------------------------------------------------

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
WAIT_FOR_SERVICE = textwrap.dedent("""
    import sys

    import rclpy
    from rot_convert_interfaces.srv import ConvertRotation

    rclpy.init()
    node = rclpy.create_node('docs_example_probe')
    client = node.create_client(ConvertRotation, '/rot_convert/convert')
    ready = client.wait_for_service(timeout_sec=30.0)
    node.destroy_node()
    rclpy.shutdown()
    sys.exit(0 if ready else 1)
""")


def _all_blocks():
    return [block for path in doc_files() for block in blocks(path)]


def _examples():
    return [b for b in _all_blocks()
            if b.lang in ('console', 'python', 'pycon') and not b.marker.startswith('skip')]


def _env(tmp_path):
    """Return the environment of an example: rot-convert (the source tree's) on the PATH."""
    bin_dir = tmp_path / 'bin'
    bin_dir.mkdir(exist_ok=True)
    shim = bin_dir / 'rot-convert'
    shim.write_text(f'#!/bin/sh\nexec {sys.executable} -m rot_convert.cli "$@"\n')
    shim.chmod(0o755)
    env = dict(os.environ)
    env.pop('PYTEST_ADDOPTS', None)
    env['PATH'] = f'{bin_dir}{os.pathsep}{env.get("PATH", "")}'
    env['PYTHONPATH'] = os.pathsep.join(
        p for p in (str(PACKAGE_SOURCE), env.get('PYTHONPATH', '')) if p)
    env['COLUMNS'] = '80'  # argparse wraps its usage text to the terminal's width
    return env


def _trimmed(lines):
    lines = [line.rstrip() for line in lines]
    while lines and not lines[-1]:
        lines.pop()
    return lines


def lines_match(shown, actual):
    """Return whether `actual` lines are the `shown` ones, a shown `...` line matching any."""
    if not shown:
        return not actual
    if shown[0].strip() == '...':
        return any(lines_match(shown[1:], actual[i:]) for i in range(len(actual) + 1))
    return bool(actual) and shown[0] == actual[0] and lines_match(shown[1:], actual[1:])


def _console_steps(text):
    """Return [(command, shown output lines)] of a console block."""
    steps, continued = [], False
    for line in text.splitlines():
        if continued:
            steps[-1][0] += '\n' + line
        elif line.startswith('$ '):
            steps.append([line[2:], []])
        elif steps:
            steps[-1][1].append(line)
        continued = bool(steps) and not steps[-1][1] and line.endswith('\\')
    return [(command, _trimmed(shown)) for command, shown in steps]


def _run_console(block, tmp_path):
    env, work = _env(tmp_path), tmp_path / 'work'
    work.mkdir()
    steps = _console_steps(block.text)
    assert steps, f'{block.where}: a console block without `$ ` commands'
    for command, shown in steps:
        shown_file = re.fullmatch(r'cat (\S+)', command.strip())
        if shown_file and not (work / shown_file.group(1)).exists():
            (work / shown_file.group(1)).write_text('\n'.join(shown) + '\n')
        done = subprocess.run(['bash', '--noprofile', '--norc', '-c', command], cwd=work,
                              env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, timeout=TIMEOUT)
        actual = _trimmed(done.stdout.splitlines())
        assert lines_match(shown, actual), (
            f'{block.where}: $ {command}\n--- shown:\n' + '\n'.join(shown) +
            '\n--- printed:\n' + '\n'.join(actual))


def _run_doctest(block):
    test = doctest.DocTestParser().get_doctest(
        block.text, {}, block.where, str(block.path), block.line)
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    report = []
    runner.run(test, out=report.append)
    assert runner.failures == 0, ''.join(report)


def _shown_prints(block):
    shown = []
    for line in block.text.splitlines():
        match = re.match(r'print\(.*\)\s+# ?(.*)$', line)
        if match:
            shown.append(match.group(1).rstrip())
        else:
            assert not line.lstrip().startswith('print('), (
                f'{block.where}: show what `{line.strip()}` prints in a `# ...` comment')
    return shown


def _start_node(env, log):
    node = subprocess.Popen([sys.executable, '-m', 'rot_convert'], env=env, stdout=log,
                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                            start_new_session=True)
    probe = subprocess.run([sys.executable, '-c', WAIT_FOR_SERVICE], env=env,
                           capture_output=True, text=True, timeout=60)
    return node, probe.returncode == 0


def _stop(process):
    if process.poll() is None:
        process.send_signal(2)
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(timeout=10)


def _run_script(block, tmp_path):
    shown = _shown_prints(block)
    env = _env(tmp_path)
    script = tmp_path / 'example.py'
    script.write_text(block.text)
    node = None
    log = open(tmp_path / 'node.log', 'w')
    try:
        if block.marker == 'with-node':
            node, ready = _start_node(env, log)
            assert ready, (tmp_path / 'node.log').read_text()
        start = time.monotonic()
        done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=TIMEOUT)
        elapsed = time.monotonic() - start
    finally:
        if node is not None:
            _stop(node)
        log.close()
    assert done.returncode == 0, f'{block.where} failed after {elapsed:.1f} s:\n{done.stderr}'
    assert _trimmed(done.stdout.splitlines()) == shown, (
        f'{block.where}:\n--- shown:\n' + '\n'.join(shown) + '\n--- printed:\n' + done.stdout)


def test_the_blocks_not_run_are_listed():
    marked = {(str(b.path.relative_to(REPO)), b.first_line)
              for b in _all_blocks() if b.marker.startswith('skip')}
    assert marked == NOT_RUN, 'update NOT_RUN (keep it short: only what cannot run here)'


def test_the_matcher():
    assert _console_steps('$ a \\\n  | b\nout\n\n$ c\n') == [('a \\\n  | b', ['out']), ('c', [])]
    assert lines_match(['a', '...'], ['a', 'b', 'c'])
    assert lines_match(['a', '...', 'c'], ['a', 'c'])
    assert not lines_match(['a', 'b'], ['a', 'c'])
    assert not lines_match(['a'], ['a', 'b'])


@pytest.mark.parametrize('block', _examples(), ids=lambda b: b.where)
def test_example_runs_as_shown(block, tmp_path):
    if block.lang == 'console':
        _run_console(block, tmp_path)
    elif '>>>' in block.text:
        _run_doctest(block)
    else:
        _run_script(block, tmp_path)

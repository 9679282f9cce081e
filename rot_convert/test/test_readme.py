"""The README's two commands exist, and CI runs the README's test command."""

import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[2]


def _first_block_under(heading_word, text):
    """Return the first code block after the first heading that contains `heading_word`."""
    match = re.search(rf'^#+ [^\n]*\b{heading_word}\b[^\n]*\n(.*?)^```\w*\n(.*?)^```',
                      text, re.M | re.S)
    assert match, f'README has no heading with "{heading_word}" followed by a code block'
    return match.group(2).strip()


def test_readme_gives_a_run_and_a_test_command():
    readme = (REPO / 'README.md').read_text()
    run = _first_block_under('Run', readme)
    test = _first_block_under('Test', readme)
    assert run.count('\n') == 0 and test.count('\n') == 0, 'each is one command'
    assert (REPO / run.split()[0]).is_file()
    assert (REPO / test.split()[0]).is_file()


def test_ci_runs_the_readme_test_command():
    readme = (REPO / 'README.md').read_text()
    test = _first_block_under('Test', readme)
    ci = (REPO / '.ci' / 'run').read_text()
    commands = [line.strip() for line in ci.splitlines()
                if line.strip() and not line.lstrip().startswith('#')]
    assert any(line.endswith(test) for line in commands), ci


def _layout_block():
    readme = (REPO / 'README.md').read_text()
    match = re.search(r'^## Repository layout\n+```\n(.*?)^```', readme, re.M | re.S)
    assert match, 'README has a Repository layout section with one code block'
    return match.group(1)


def test_layout_names_only_files_that_exist():
    layout = _layout_block()
    names = set(re.findall(r'[\w.-]+\.(?:py|md|svg|png|txt|json|yaml|xml|cfg|toml|ini|srv)\b',
                           layout))
    present = {path.name for path in REPO.rglob('*') if '.venv' not in path.parts}
    missing = sorted(name for name in names if name not in present)
    assert not missing, f'README layout names files that do not exist: {missing}'


def test_layout_names_every_module_and_script():
    layout = _layout_block()
    words = set(re.findall(r'[\w-]+', layout))
    package = REPO / 'rot_convert' / 'rot_convert'
    modules = {path.stem for path in package.rglob('*.py') if path.stem != '__init__'}
    scripts = {path.stem for path in (REPO / 'scripts').iterdir() if path.is_file()}
    bench = {path.stem for path in (REPO / 'bench').glob('*.py')}
    unnamed = sorted(name for name in modules | scripts | bench
                     if name not in words and name.replace('_', '-') not in words)
    assert not unnamed, f'README layout does not name: {unnamed}'

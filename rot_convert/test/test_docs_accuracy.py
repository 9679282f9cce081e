"""
The accuracy figures of README.md and docs/core.md are those of bench/accuracy_results.json.

That file is written by one full run of ``python bench/accuracy.py --json
bench/accuracy_results.json`` and committed; both documents hold the table that
``bench/accuracy.py`` renders from it, and every figure written as d.dde-dd in their accuracy
sections is one of its figures.
"""

import importlib.util
import json
import pathlib
import re

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
RESULTS = REPO / 'bench' / 'accuracy_results.json'
# (document, heading of its accuracy section)
SECTIONS = ((REPO / 'README.md', '## Accuracy'), (REPO / 'docs' / 'core.md',
                                                  '## Accuracy (measured)'))
FIGURE = re.compile(r'\d\.\d\de-\d\d')


@pytest.fixture(scope='module')
def results():
    return json.loads(RESULTS.read_text())


@pytest.fixture(scope='module')
def bench():
    spec = importlib.util.spec_from_file_location('accuracy_bench', REPO / 'bench' / 'accuracy.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def section(path, heading):
    """Return the text of a Markdown section: from its heading to the next of its level."""
    text = path.read_text()
    start = text.index(heading + '\n')
    level = heading.split(' ')[0]
    end = text.find('\n%s ' % level, start + len(heading))
    return text[start:end if end >= 0 else len(text)]


def figures(results):
    out = {'%.2e' % results['worst']}
    for row in results['rows']:
        out.update('%.2e' % row[k] for k in ('rot_convert', 'scipy', 'transforms3d')
                   if row[k] is not None)
    return out


def test_the_results_are_a_full_run(results):
    assert results['n'] == 1_000_000 and results['seed'] == 0
    assert len(results['summary']) >= 9


@pytest.mark.parametrize('path, heading', SECTIONS, ids=['README', 'core.md'])
def test_the_documents_hold_the_table_of_the_results(bench, results, path, heading):
    assert bench.markdown(results) in section(path, heading)


@pytest.mark.parametrize('path, heading', SECTIONS, ids=['README', 'core.md'])
def test_every_figure_of_the_section_is_a_result(results, path, heading):
    known = figures(results)
    text = section(path, heading)
    unknown = sorted(set(FIGURE.findall(text)) - known)
    assert not unknown, 'figures in %s not in %s: %s' % (path.name, RESULTS.name, unknown)
    assert '%.2e' % results['worst'] in text

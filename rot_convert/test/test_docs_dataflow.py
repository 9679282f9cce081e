"""docs/dataflow.svg is drawn from the node's tables (scripts/draw_dataflow.py) and is current."""

import importlib.util
import re

import pytest
from rot_convert.testing.processes import repository_root

pytestmark = pytest.mark.ros  # the topic and parameter tables import rclpy's message packages

REPO = repository_root()


@pytest.fixture(scope='module')
def drawer():
    if REPO is None:
        pytest.skip('needs the repository checkout (scripts/draw_dataflow.py), not an install')
    spec = importlib.util.spec_from_file_location('draw_dataflow',
                                                  REPO / 'scripts' / 'draw_dataflow.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_committed_picture_is_what_the_tables_draw(drawer):
    committed = (REPO / 'docs' / 'dataflow.svg').read_text()
    assert committed == drawer.draw(), (
        'docs/dataflow.svg is stale: run python scripts/draw_dataflow.py')


def test_picture_names_every_topic_parameter_and_service_field(drawer):
    from rot_convert.ros.parameters import PARAMETERS
    from rot_convert.ros.topics import INPUTS, OUTPUTS

    svg = (REPO / 'docs' / 'dataflow.svg').read_text()
    texts = re.findall(r'>([^<>]+)</text>', svg)
    for topic in INPUTS + OUTPUTS:
        assert topic.relative in texts, topic.relative
        assert topic.type_name.replace('/msg/', '/') in texts, topic.type_name
    for parameter in PARAMETERS:
        assert parameter.name in texts, parameter.name
    request, response = drawer.service_fields()
    fields = ' '.join(texts)
    for name in request + response:
        assert re.search(rf'\b{name}\b', fields), name


def test_readme_alt_text_counts_the_topics(drawer):
    from rot_convert.ros.topics import INPUTS, OUTPUTS

    readme = (REPO / 'README.md').read_text()
    alt = re.search(r'!\[data flow: ([^\]]*)\]\(docs/dataflow\.svg\)', readme)
    assert alt, 'README shows docs/dataflow.svg with an alt text'
    counts = drawer.ALT_COUNTS.search(alt.group(1))
    assert counts, alt.group(1)
    assert (int(counts.group(1)), int(counts.group(2))) == (len(INPUTS), len(OUTPUTS))

"""Every shipped ``config/<node>.yaml`` sets exactly the parameters its node declares: a user
who starts from the file sees every knob, and none that the node ignores."""

from importlib import import_module
from pathlib import Path

import pytest
import yaml

SRC = Path(__file__).resolve().parents[1] / 'src'
CONFIGS = sorted(path for path in SRC.glob('*/config/*.yaml')
                 if (path.parents[1] / path.parents[1].name / f'{path.stem}_node.py').is_file())


def _flat(tree: dict, prefix: str = '') -> set[str]:
    """``{'a': {'b': 1}}`` -> ``{'a.b'}``: dotted parameter names are nested in YAML."""
    names = set()
    for key, value in tree.items():
        name = f'{prefix}{key}'
        names |= _flat(value, name + '.') if isinstance(value, dict) else {name}
    return names


def test_every_node_with_a_config_file_is_checked():
    assert {path.stem for path in CONFIGS} >= {
        'plant_sim', 'state_publisher', 'target_sim', 'nav_noise', 'ctc_controller', 'guidance',
        'episode_monitor', 'recorder', 'replay'}


@pytest.mark.parametrize('path', CONFIGS, ids=lambda path: path.stem)
def test_the_config_file_sets_the_declared_parameters(path):
    package = path.parents[1].name
    node = import_module(f'{package}.{path.stem}_node')
    declared = {param.name for param in node.PARAMS} | {
        name for name, *_ in getattr(node, 'ARRAY_PARAMS', ())}      # the recorder's lists
    (section,) = yaml.safe_load(path.read_text()).values()
    assert _flat(section['ros__parameters']) == declared

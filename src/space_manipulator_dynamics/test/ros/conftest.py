"""What the node tests share: rclpy on a loopback domain of the test module's own, the episode
file a node reads, and the node's parameter overrides."""

import os

import pytest
import rclpy
import yaml
from space_manipulator_dynamics.core.plant import PlantConfig, PlantSetup
from spacegnc_util.core.dataclass_io import to_dict


@pytest.fixture
def params():
    """The node's parameter overrides; a test sets them with ``parametrize('params', ...)``."""
    return {}


@pytest.fixture
def ros(request):
    """rclpy initialised on domain ``DOMAIN`` (the test module's) + pid % 50, loopback only."""
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(domain_id=request.module.DOMAIN + os.getpid() % 50)
    yield
    rclpy.try_shutdown()


@pytest.fixture
def episode_file(tmp_path):
    """Writes the episode file a node reads (the default plant plus ``sections``); its path."""
    def write(**sections) -> str:
        path = tmp_path / 'episode.yaml'
        path.write_text(yaml.safe_dump({'plant': to_dict(PlantSetup(PlantConfig())), **sections}))
        return str(path)
    return write

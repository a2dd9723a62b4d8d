"""ros2 launch file of one motion-synchronisation episode, for machines with ROS 2 Jazzy.

The episode file comes from spacegnc (one scenario file for every node):

    spacegnc launch motion_sync --seed 0 --write-only --out run
    ros2 launch episode_loop motion_sync.launch.py episode_file:=$PWD/run/episode.yaml

The nodes, parameters and remappings are ``spacegnc launch``'s: both are built from the node
table ``episode_loop.graph_nodes.EPISODE_GRAPH``. ``record:=DIR`` adds the recorder.
"""

from episode_loop.graph_nodes import ARGUMENTS, EPISODE_GRAPH, Arg, IfRecording
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PythonExpression
from launch_ros.actions import Node


def _value(value, record):
    """A parameter of the table as the launch file gives it: an argument by substitution."""
    if isinstance(value, Arg):
        return LaunchConfiguration(value.name)
    if isinstance(value, IfRecording):
        return PythonExpression([f"{value.yes!r} if '", record, f"' else {value.no!r}"])
    return value


def generate_launch_description() -> LaunchDescription:
    record = LaunchConfiguration('record')
    recording = IfCondition(PythonExpression(["'", record, "' != ''"]))
    nodes = [
        Node(package=node.package, executable=node.executable, name=node.node_name,
             output='screen', remappings=list(node.remappings),
             parameters=[{name: _value(value, record) for name, value in node.parameters}],
             **({'condition': recording} if node.recording else {}))
        for node in EPISODE_GRAPH]
    arguments = [
        DeclareLaunchArgument(name, description=description,
                              **({} if default is None else {'default_value': default}))
        for name, (default, description) in ARGUMENTS.items()]
    return LaunchDescription([*arguments, *nodes])

"""ros2 launch file of one motion-synchronisation episode, for machines with ROS 2 Jazzy.

The episode file comes from spacegnc (one scenario file for every node):

    spacegnc launch motion_sync --seed 0 --write-only --out run
    ros2 launch episode_loop motion_sync.launch.py episode_file:=$PWD/run/episode.yaml

Same nodes, parameters and topics as ``spacegnc launch``; ``record:=DIR`` adds the recorder.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PythonExpression
from launch_ros.actions import Node

NODES = (
    ('space_manipulator_dynamics', 'plant_sim'),
    ('target_sim', 'target_sim'),
    ('navigation', 'nav_noise'),
    ('drl_guidance', 'guidance'),
    ('ctc_controller', 'ctc_controller'),
    ('episode_loop', 'episode_monitor'),
)


def generate_launch_description() -> LaunchDescription:
    episode_file = LaunchConfiguration('episode_file')
    mode = LaunchConfiguration('mode')
    record = LaunchConfiguration('record')
    nodes = []
    for package, name in NODES:
        parameters = {'episode_file': episode_file, 'use_sim_time': name != 'plant_sim'}
        if name in ('plant_sim', 'ctc_controller'):
            parameters['mode'] = mode
        if name == 'plant_sim':         # tick 0 waits for the recorder, when there is one
            parameters['recorder'] = PythonExpression(["'recorder' if '", record, "' else ''"])
        if name == 'episode_monitor':
            parameters['result_file'] = LaunchConfiguration('result_file')
        nodes.append(Node(package=package, executable=name, name=name, output='screen',
                          parameters=[parameters]))
    nodes.append(Node(package='episode_bags', executable='recorder', name='recorder',
                      parameters=[{'output': record, 'use_sim_time': True}],
                      condition=IfCondition(PythonExpression(["'", record, "' != ''"]))))
    return LaunchDescription([
        DeclareLaunchArgument('episode_file', description='episode YAML written by spacegnc'),
        DeclareLaunchArgument('mode', default_value='lockstep',
                              description='lockstep or realtime'),
        DeclareLaunchArgument('result_file', default_value='',
                              description='where the monitor writes the verdict'),
        DeclareLaunchArgument('record', default_value='',
                              description='rosbag2 directory to record to ("" = none)'),
        *nodes,
    ])

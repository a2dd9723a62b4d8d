<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spacegnc</name>
  <version>0.1.0</version>
  <description>
    The spacegnc command: a thin argparse front whose subcommands, campaign systems and
    trainers are the entry points (spacegnc.commands, spacegnc.systems, spacegnc.trainers) of
    the packages that own them.
  </description>
  <maintainer email="maintainers@spacegnc.dev">spacegnc maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- spacegnc run: the workspace's executables (episode_loop.graph.executable) -->
  <exec_depend>episode_loop</exec_depend>
  <exec_depend>spacegnc_util</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <!-- the packages whose entry points the tests load, and the bag the start-up test writes -->
  <test_depend>drl_guidance</test_depend>
  <test_depend>episode_bags</test_depend>
  <test_depend>monte_carlo</test_depend>
  <test_depend>multi_agent_docking</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

# The rosdep keys that spacegnc's package.xml files declare, what each installs with pip, and
# the top-level modules it provides: tests/test_package_deps.py checks with it, without network,
# that every package declares what it imports (the `rosdep check --from-paths src` of this repo)
# and that every key a package.xml names is one of these, a ROS package or a workspace package.
#
# defined_by: rosdistro  - the key is in ros/rosdistro (rosdep/python.yaml, or a Jazzy package
#                          of jazzy/distribution.yaml), checked at rosdistro_commit below
#             spacegnc   - rosdistro has no key for it: tools/rosdep/spacegnc.yaml defines it
#                          (a rosdep source; README "Installing with rosdep")
# pip: the distribution pinned in requirements.lock (what tools/bootstrap installs). Keys whose
# rosdistro rule is an apt package (python3-numpy, python3-torch, ...) install the distribution's
# release there, not our pin: requirements.lock stays the reference environment.
rosdistro_commit: 8468e88ccd523427f9131e39d2af0938f1c298b2   # 2026-08-22

keys:
  python3-numpy: {pip: numpy, imports: [numpy], defined_by: rosdistro}
  python3-scipy: {pip: scipy, imports: [scipy], defined_by: rosdistro}
  python3-yaml: {pip: pyyaml, imports: [yaml], defined_by: rosdistro}
  python3-matplotlib: {pip: matplotlib, imports: [matplotlib, mpl_toolkits],
                       defined_by: rosdistro}
  python3-pytest: {pip: pytest, imports: [pytest], defined_by: rosdistro}
  python3-tqdm: {pip: tqdm, imports: [tqdm], defined_by: rosdistro}
  # a Jazzy package (ros-jazzy-pinocchio); on pip the wheel is called pin
  pinocchio: {pip: pin, imports: [pinocchio], defined_by: rosdistro}
  # a Jazzy package (ros-jazzy-coal); pin's wheel depends on the coal wheel
  coal: {pip: coal, imports: [coal], defined_by: rosdistro}
  # a Jazzy package (ros-jazzy-proxsuite): the safety filter's QP solver
  proxsuite: {pip: proxsuite, imports: [proxsuite], defined_by: rosdistro}
  python3-torch: {pip: torch, imports: [torch], defined_by: rosdistro}
  python3-gymnasium-pip: {pip: gymnasium, imports: [gymnasium], defined_by: rosdistro}
  python3-stable-baselines3-pip: {pip: stable-baselines3, imports: [stable_baselines3],
                                  defined_by: rosdistro}
  python3-torchrl-pip: {pip: torchrl, imports: [torchrl], defined_by: rosdistro}
  python3-onnxruntime-pip: {pip: onnxruntime, imports: [onnxruntime], defined_by: rosdistro}
  python3-rosbags-pip: {pip: rosbags, imports: [rosbags], defined_by: rosdistro}
  mcap-ros2-support: {pip: mcap-ros2-support, imports: [mcap_ros2], defined_by: rosdistro}
  python3-onnx-pip: {pip: onnx, imports: [onnx], defined_by: spacegnc}
  # not imported: torch.onnx.export's default exporter needs it (drl_guidance.interop)
  python3-onnxscript-pip: {pip: onnxscript, imports: [onnxscript], defined_by: spacegnc}
  python3-mcap-pip: {pip: mcap, imports: [mcap], defined_by: spacegnc}
  python3-zstandard-pip: {pip: zstandard, imports: [zstandard], defined_by: spacegnc}
  python3-tensordict-pip: {pip: tensordict, imports: [tensordict], defined_by: spacegnc}
  python3-ray-pip: {pip: ray, imports: [ray], defined_by: spacegnc}
  python3-foxglove-sdk-pip: {pip: foxglove-sdk, imports: [foxglove], defined_by: spacegnc}

# ROS 2 Jazzy packages (jazzy/distribution.yaml at rosdistro_commit; on pip, the ros-jazzy-*
# wheels of requirements.lock): the key is the package's name, and so is its module.
ros:
  - ament_index_python
  - builtin_interfaces
  - diagnostic_msgs
  - geometry_msgs
  - launch
  - launch_ros
  - nav_msgs
  - rcl_interfaces
  - rclpy
  - rosgraph_msgs
  - sensor_msgs
  - std_msgs
  # a Jazzy package (geometry2); where the pip wheels lack it, tools/bootstrap builds upstream's
  # own from vendor/tf2_msgs
  - tf2_msgs
  - trajectory_msgs
  - visualization_msgs

# rosdep rules for the keys spacegnc's package.xml files use that ros/rosdistro does not define
# (tools/rosdep_keys.yaml lists every key, these marked defined_by: spacegnc). To use them:
#   echo "yaml file://$PWD/tools/rosdep/spacegnc.yaml" | \
#       sudo tee /etc/ros/rosdep/sources.list.d/50-spacegnc.list && rosdep update
python3-foxglove-sdk-pip:
  debian: {pip: {packages: [foxglove-sdk]}}
  fedora: {pip: {packages: [foxglove-sdk]}}
  osx: {pip: {packages: [foxglove-sdk]}}
  ubuntu: {pip: {packages: [foxglove-sdk]}}
python3-mcap-pip:
  debian: {pip: {packages: [mcap]}}
  fedora: {pip: {packages: [mcap]}}
  osx: {pip: {packages: [mcap]}}
  ubuntu: {pip: {packages: [mcap]}}
python3-onnx-pip:
  debian: {pip: {packages: [onnx]}}
  fedora: {pip: {packages: [onnx]}}
  osx: {pip: {packages: [onnx]}}
  ubuntu: {pip: {packages: [onnx]}}
python3-onnxscript-pip:
  debian: {pip: {packages: [onnxscript]}}
  fedora: {pip: {packages: [onnxscript]}}
  osx: {pip: {packages: [onnxscript]}}
  ubuntu: {pip: {packages: [onnxscript]}}
python3-ray-pip:
  debian: {pip: {packages: [ray]}}
  fedora: {pip: {packages: [ray]}}
  osx: {pip: {packages: [ray]}}
  ubuntu: {pip: {packages: [ray]}}
python3-tensordict-pip:
  debian: {pip: {packages: [tensordict]}}
  fedora: {pip: {packages: [tensordict]}}
  osx: {pip: {packages: [tensordict]}}
  ubuntu: {pip: {packages: [tensordict]}}
python3-zstandard-pip:
  debian: {pip: {packages: [zstandard]}}
  fedora: {pip: {packages: [zstandard]}}
  osx: {pip: {packages: [zstandard]}}
  ubuntu: {pip: {packages: [zstandard]}}

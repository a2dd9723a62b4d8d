"""Start-up time of the guidance node: the torch policy file against its ONNX export.

Each sample is one fresh process (as ``spacegnc launch`` starts one): the interpreter, the
node's imports, ``rclpy.init``, the node built on an episode file with ``policy_file`` set (the
policy loaded and checked, its first action taken on a zero observation), timed from the
process's start to the node being ready, by the parent's clock. The ONNX file is exported from
the same shipped policy first (``spacegnc policy export ppo --onnx``). Prints the machine, the
median of ``--repeats`` (5) for each, their ratio, and whether the ONNX process imported torch.

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/guidance_startup.py
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from drl_guidance.core.policy import SHIPPED_POLICY, load_policy
from drl_guidance.interop import export_onnx
from episode_loop.graph import write_episode_file
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
from machine import describe

#: The child: build the node, act once, say whether torch came in, exit.
CHILD = """
import sys
import numpy as np
import rclpy
from drl_guidance.guidance_node import GuidanceNode
rclpy.init(args=['--ros-args', '-p', 'episode_file:=' + sys.argv[1],
                 '-p', 'policy_file:=' + sys.argv[2]])
node = GuidanceNode()
node._guidance.policy.act(np.zeros(node._guidance.policy.meta['observation_size'], np.float32))
print('torch' in sys.modules, flush=True)
node.destroy_node()
rclpy.try_shutdown()
"""


def start_up(episode: Path, policy: Path) -> tuple[float, bool]:
    """Seconds from the process's start to its node acting; whether it imported torch."""
    start = time.perf_counter()
    done = subprocess.run([sys.executable, '-c', CHILD, str(episode), str(policy)],
                          capture_output=True, text=True, timeout=300, check=True)
    return time.perf_counter() - start, done.stdout.strip().splitlines()[-1] == 'True'


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=5)
    args = parser.parse_args()
    import onnxruntime
    import torch

    print(describe())
    print(f'torch {torch.__version__}, onnxruntime {onnxruntime.__version__}, load average '
          f'{os.getloadavg()[0]:.1f} at the start')
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        episode = write_episode_file(episode_setup(MotionSyncScenario()), tmp)
        onnx_file = tmp / 'motion_sync_ppo.onnx'
        export_onnx(load_policy(SHIPPED_POLICY), onnx_file)
        start_up(episode, SHIPPED_POLICY)          # warm the disk cache for both
        start_up(episode, onnx_file)
        times: dict[str, list[float]] = {'torch': [], 'onnx': []}
        imported: dict[str, bool] = {}
        for _ in range(args.repeats):             # interleaved: drift in the load hits both
            for name, policy in (('torch', SHIPPED_POLICY), ('onnx', onnx_file)):
                seconds, imported[name] = start_up(episode, policy)
                times[name].append(seconds)
    median = {name: statistics.median(values) for name, values in times.items()}
    for name, values in times.items():
        print(f'{name:5s} policy: start-up median {median[name]:.3f} s of {args.repeats} '
              f'({", ".join(f"{v:.3f}" for v in values)}); torch imported: {imported[name]}')
    print(f'ONNX start-up / torch start-up = {median["onnx"] / median["torch"]:.2f} (load '
          f'average {os.getloadavg()[0]:.1f} at the end)')


if __name__ == '__main__':
    main()

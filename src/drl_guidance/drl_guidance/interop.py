"""Policies in and out of the formats others load: ONNX and Stable-Baselines3 zips.

- :func:`export_onnx`: the actor's mean as an ONNX graph (``torch.onnx.export``), sealed with
  the policy's metadata and a digest (:mod:`.core.onnx_policy`), and refused unless onnxruntime
  reproduces torch's actions to ``ATOL`` on a fixed set of observations.
- :func:`export_sb3`: an SB3 ``PPO`` zip whose deterministic ``predict`` is the policy's action
  (the actor's weights; the log-std from the training config's ``log_std_init``; the critic is
  SB3's fresh one, untrained: fine-tuning from it starts the value function anew).
- :func:`import_sb3`: the actor of an SB3 model of any algorithm (PPO/A2C's
  ``ActorCriticPolicy``, SAC, TD3/DDPG) as a policy file, refused unless its observation and
  action fit the task and this module's actor reproduces SB3's ``predict`` to ``ATOL``.

An SB3 zip's ``data`` is cloudpickle: loading one (``import``, and SB3's own ``PPO.load``) runs
whatever code it holds, so import only zips you trust. What comes out is a weights-only policy
file, checked by its digest on every load (:mod:`.core.policy`).
"""

from __future__ import annotations

import hashlib
import logging
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from .core.observation import MAX_JOINT_RATE, OBSERVATION_SIZE
from .core.onnx_policy import INPUT, OUTPUT, load_onnx_policy, seal
from .core.policy import Policy, load_policy, save_policy

#: Largest difference allowed between the exported or imported actor and its source, per action.
ATOL = 1e-6
#: SB3 activation classes and the metadata's names for them.
ACTIVATIONS = {nn.Tanh: 'tanh', nn.ReLU: 'relu'}


def check_observations(size: int, count: int = 256, seed: int = 0) -> NDArray[np.float32]:
    """The observations exports and imports are checked on: N(0, 1) draws (the observation's
    blocks are scaled to O(1)) and a few of 5 sigma, some past the action clip."""
    rng = np.random.default_rng(seed)
    obs = rng.standard_normal((count, size))
    obs[: count // 8] *= 5.0
    return obs.astype(np.float32)


def _worst(a: NDArray, b: NDArray) -> float:
    return float(np.max(np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64))))


def export_onnx(policy: Policy, out: Path, atol: float = ATOL) -> float:
    """Write ``policy``'s actor to ``out`` as a sealed ONNX policy; the largest difference of
    onnxruntime's actions from torch's (<= ``atol``, else ValueError and nothing written).

    onnxruntime's float32 Tanh is an approximation (up to 2.7e-7 from the exact value, torch's
    3e-8), which the layers after it amplify by their weights: the shipped policy stays at
    5.4e-7, an actor of larger weights may not, and is refused unless ``atol`` is raised."""
    import onnx

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + '.tmp')
    example = torch.zeros(1, int(policy.meta['observation_size']))
    # torch's exporter (torch.export, then onnxscript): plain Gemm/Tanh, any batch size. Its
    # registry warns once per torchvision operator it cannot register; no policy uses them.
    registry = logging.getLogger('torch.onnx._internal.exporter._registration')
    level = registry.level
    registry.setLevel(logging.ERROR)
    try:
        program = torch.onnx.export(policy.actor, (example,), input_names=[INPUT],
                                    output_names=[OUTPUT], dynamo=True, verbose=False,
                                    dynamic_shapes=({0: torch.export.Dim('batch')},))
    finally:
        registry.setLevel(level)
    program.save(str(tmp))
    model = onnx.load_model(str(tmp))
    onnx.checker.check_model(model)
    onnx.save_model(seal(model, policy.meta), str(tmp))
    try:
        exported = load_onnx_policy(tmp)
        obs = check_observations(int(policy.meta['observation_size']))
        worst = max(_worst(exported.act(o), policy.act(o)) for o in obs)
        if worst > atol:
            raise ValueError(f'{out}: onnxruntime differs from torch by {worst:.3g} > {atol:g} '
                             '(nothing written; --atol to accept more)')
        tmp.replace(out)
    finally:
        tmp.unlink(missing_ok=True)
    return worst


def _spaces_env(observation_size: int, action_size: int) -> Any:
    """The Gymnasium env an SB3 model is built on when only its spaces matter (never
    stepped): the task's observation Box and its action Box in [-1, 1]."""
    import gymnasium as gym

    class Spaces(gym.Env):
        observation_space = gym.spaces.Box(-np.inf, np.inf, (observation_size,), np.float32)
        action_space = gym.spaces.Box(-1.0, 1.0, (action_size,), np.float32)

        def reset(self, *, seed=None, options=None):
            raise NotImplementedError('a spaces-only env for building SB3 models')

        def step(self, action):
            raise NotImplementedError('a spaces-only env for building SB3 models')

    return Spaces()


def export_sb3(policy: Policy, out: Path, atol: float = ATOL) -> float:
    """Write ``policy`` as an SB3 PPO zip (``out``, ``.zip`` added by SB3 if missing); the
    largest difference of ``PPO.load(out).predict(obs, deterministic=True)`` from
    ``policy.act`` (<= ``atol``, else ValueError)."""
    from stable_baselines3 import PPO

    meta = policy.meta
    if meta.get('output', 'linear') != 'linear':
        raise ValueError(f'policy_file {policy.path}: meta.output is {meta["output"]!r} (an '
                         "actor imported from SAC or TD3): a PPO zip's deterministic action "
                         'is its last layer, clipped; export this one with --onnx')
    activation = {name: cls for cls, name in ACTIVATIONS.items()}[meta['activation']]
    hidden = [int(h) for h in meta['hidden']]
    log_std = float(meta.get('config', {}).get('ppo', {}).get('log_std_init', -2.3))
    env = _spaces_env(int(meta['observation_size']), int(meta['action_size']))
    model = PPO('MlpPolicy', env, device='cpu', seed=0, policy_kwargs={
        'net_arch': {'pi': hidden, 'vf': hidden}, 'activation_fn': activation,
        'log_std_init': log_std})
    state = {('mlp_extractor.' + key if key.startswith('policy_net.') else key): value
             for key, value in policy.actor.state_dict().items()}
    missing, unexpected = model.policy.load_state_dict(state, strict=False)
    assert not unexpected and all(key.startswith(('mlp_extractor.value_net.', 'value_net.',
                                                  'log_std')) for key in missing), missing
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    model.save(out)
    saved = out if out.suffix == '.zip' else out.with_name(out.name + '.zip')
    loaded = PPO.load(saved, device='cpu')
    obs = check_observations(int(meta['observation_size']))
    worst = max(_worst(loaded.predict(o, deterministic=True)[0], policy.act(o)) for o in obs)
    if worst > atol:
        saved.unlink()
        raise ValueError(f'{saved}: PPO.load(...).predict differs from the policy by '
                         f'{worst:.3g} > {atol:g}')
    return worst


def _linear_stack(state: dict[str, torch.Tensor], prefix: str, where: str
                  ) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """The (weight, bias) of the Linear layers ``prefix{0,2,4,...}`` (SB3's ``create_mlp``:
    a Linear then an activation, in turn)."""
    layers, i = [], 0
    while f'{prefix}{i}.weight' in state:
        if f'{prefix}{i}.bias' not in state:
            raise ValueError(f'{where}: {prefix}{i} has no bias')
        layers.append((state[f'{prefix}{i}.weight'], state[f'{prefix}{i}.bias']))
        i += 2
    if f'{prefix}{i - 1}.weight' in state or f'{prefix}{i + 1}.weight' in state:
        raise ValueError(f'{where}: {prefix}* is not an MLP of Linear layers and activations')
    return layers


def _sb3_actor(data: dict[str, Any], state: dict[str, torch.Tensor], where: str
               ) -> tuple[list[tuple[torch.Tensor, torch.Tensor]], tuple[torch.Tensor,
                                                                         torch.Tensor], str, str]:
    """The hidden layers, the output layer, the activation and the output squash of an SB3
    policy's deterministic actor, whatever the algorithm."""
    kwargs = data.get('policy_kwargs') or {}
    extractor = sorted(key for key in state if 'features_extractor.' in key)
    if extractor:
        raise ValueError(f'{where}: policy has a features extractor with weights '
                         f'({extractor[0]}): only MLP actors on a flat observation import')
    if 'action_net.weight' in state:                              # PPO, A2C
        hidden = _linear_stack(state, 'mlp_extractor.policy_net.', where)
        output = (state['action_net.weight'], state['action_net.bias'])
        default, squash = nn.Tanh, 'tanh' if kwargs.get('squash_output') else 'linear'
    elif 'actor.mu.weight' in state:                              # SAC: tanh(mu(latent_pi))
        hidden = _linear_stack(state, 'actor.latent_pi.', where)
        output = (state['actor.mu.weight'], state['actor.mu.bias'])
        default, squash = nn.ReLU, 'tanh'
    elif 'actor.mu.0.weight' in state:                            # TD3, DDPG: mu ends in Tanh
        *hidden, output = _linear_stack(state, 'actor.mu.', where)
        default, squash = nn.ReLU, 'tanh'
    else:
        raise ValueError(f'{where}: policy holds no actor SB3 names (action_net, actor.mu): '
                         f'keys {sorted(state)[:4]}...')
    if not hidden:
        raise ValueError(f'{where}: policy_kwargs.net_arch: the actor has no hidden layer')
    activation = kwargs.get('activation_fn', default)
    if activation not in ACTIVATIONS:
        raise ValueError(f'{where}: policy_kwargs.activation_fn {activation!r} is not one of '
                         f'{sorted(cls.__name__ for cls in ACTIVATIONS)}')
    return hidden, output, ACTIVATIONS[activation], squash


def import_sb3(zip_path: Path, out: Path, model: Any, task: str,
               max_joint_rate: float = MAX_JOINT_RATE) -> float:
    """Write the actor of the SB3 model in ``zip_path`` as the policy file ``out`` for ``task``
    (whose servicer ``model`` gives the action size); the largest difference of its actions
    from SB3's deterministic ``predict`` (<= ``ATOL``). A misfit raises one ValueError naming
    the field (``observation_space``, ``action_space``, ``policy_kwargs...``)."""
    from stable_baselines3.common.save_util import load_from_zip_file

    from .core.policy_check import check_fit

    zip_path = Path(zip_path)
    where = f'sb3 model {zip_path}'
    if not zip_path.is_file() or not zipfile.is_zipfile(zip_path):
        raise ValueError(f'{where}: not a zip file')
    try:
        data, params, _ = load_from_zip_file(zip_path, device='cpu', print_system_info=False)
    except Exception as exc:  # SB3 raises whatever its unpickling or torch.load raise
        raise ValueError(f'{where}: SB3 cannot load it ({type(exc).__name__}: {exc})') from None
    if not data or 'policy' not in (params or {}):
        raise ValueError(f'{where}: holds no policy parameters (policy.pth)')
    from space_manipulator_dynamics.core.model import ServicerModel

    action_size = ServicerModel(model).layout.n_arm
    obs_space, action_space = data.get('observation_space'), data.get('action_space')
    if getattr(obs_space, 'shape', None) != (OBSERVATION_SIZE,):
        raise ValueError(f'{where}: observation_space {obs_space} does not fit the {task} '
                         f'observation, a Box of shape ({OBSERVATION_SIZE},)')
    if getattr(action_space, 'shape', None) != (action_size,):
        raise ValueError(f'{where}: action_space {action_space} does not fit the {task} '
                         f'action, a Box of shape ({action_size},)')
    if not (np.all(action_space.low == -1.0) and np.all(action_space.high == 1.0)):
        raise ValueError(f'{where}: action_space bounds are [{action_space.low.min()}, '
                         f'{action_space.high.max()}], the {task} action is in [-1, 1] units '
                         'of max_joint_rate')
    state = params['policy']
    hidden, (weight, bias), activation, squash = _sb3_actor(data, state, where)
    actor = {}
    for i, (w, b) in enumerate(hidden):
        actor[f'policy_net.{2 * i}.weight'], actor[f'policy_net.{2 * i}.bias'] = w, b
    actor['action_net.weight'], actor['action_net.bias'] = weight, bias
    policy_class = data.get('policy_class')
    meta = {'observation_size': OBSERVATION_SIZE, 'action_size': action_size,
            'hidden': [int(w.shape[0]) for w, _ in hidden], 'activation': activation,
            'output': squash, 'max_joint_rate': float(max_joint_rate),
            'imported_from': zip_path.name,
            'imported_sha256': hashlib.sha256(zip_path.read_bytes()).hexdigest(),
            'sb3_policy_class': getattr(policy_class, '__qualname__', str(policy_class)),
            'task': task}
    out = Path(out)
    try:
        save_policy(out, actor, meta)
    except ValueError as exc:
        raise ValueError(f'{where}: its actor does not make a policy file ({exc})') from None
    policy = load_policy(out)
    check_fit(policy, model)
    sb3_policy = policy_class(obs_space, action_space, lambda _: 0.0,
                              **(data.get('policy_kwargs') or {}))
    sb3_policy.load_state_dict(state)
    sb3_policy.set_training_mode(False)
    obs = check_observations(OBSERVATION_SIZE)
    worst = max(_worst(sb3_policy.predict(o, deterministic=True)[0], policy.act(o))
                for o in obs)
    if worst > ATOL:
        out.unlink()
        raise ValueError(f"{where}: the imported actor differs from SB3's predict by "
                         f'{worst:.3g} > {ATOL:g}')
    return worst

"""Campaign scenario files: the system, its guidance, fixed values and distributions; run seeds.

A scenario file (YAML)::

    system: motion_sync          # an installed system (entry-point group spacegnc.systems)
    description: paper 000, nominal
    guidance: classical          # classical | ppo | a policy file
    seed: 0                      # campaign seed (--seed overrides)
    runs: 40                     # default run count (--runs overrides)
    fixed:                       # any of the system's parameters, nested as its config nests
      duration: 420.0
      target: {radius: 1.0}
    randomisation: {}            # the system's own draw (motion_sync: paper 000's); null: none
    distributions:               # dotted parameter -> distribution, drawn per run
      omega_err_deg: {dist: uniform, low: -0.5, high: 0.5}
      servicer.payload.mass: {dist: normal, mean: 100.0, sigma: 20.0}
      locks: {dist: choice, values: [[{joint: 1}], [{joint: 2}]]}
      nav_seed: {dist: fixed, value: 3}

Seeds: run ``i`` of a campaign with seed ``S`` is ``SeedSequence(S).spawn(...)[i]``, reduced to
one 63-bit integer (the ``seed`` column); everything random in a run derives from that integer
through :meth:`RunSpec.rng`, so any run can be redone alone from ``S`` and ``i`` or from its seed.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from spacegnc_util.core.dataclass_io import from_dict
from spacegnc_util.core.validation import require

#: Top-level keys of a scenario file.
FILE_KEYS = ('system', 'description', 'guidance', 'seed', 'runs', 'fixed', 'randomisation',
             'distributions')

#: The most runs one campaign may ask for: a row each in results.csv (1e6 rows is ~0.5 GB; the
#: runs themselves are drawn one by one as workers take them, never all at once).
MAX_RUNS = 1_000_000


def check_count(name: str, value: Any, low: int, high: int | None = None) -> int:
    """``value`` if it is an integer in ``low..high``; else a ValueError naming ``name``."""
    ok = isinstance(value, int) and not isinstance(value, bool) and value >= low and (
        high is None or value <= high)
    require(ok, name, f'expected an integer >= {low}' + ('' if high is None else
                                                         f' and <= {high}') + f', got {value!r}')
    return value


@dataclass(frozen=True)
class Uniform:
    """Uniform on ``[low, high]``; ``size`` > 0 draws a vector of that many."""

    low: float
    high: float
    size: int = 0

    def __post_init__(self) -> None:
        require(math.isfinite(self.low) and math.isfinite(self.high), 'low',
                'low and high must be finite')
        require(self.high >= self.low, 'high', f'must be >= low ({self.high} < {self.low})')
        require(self.size >= 0, 'size', f'must be >= 0, got {self.size}')

    def sample(self, rng: np.random.Generator) -> Any:
        return np.asarray(rng.uniform(self.low, self.high, self.size or None)).tolist()

    def extremes(self) -> tuple[Any, ...]:
        return tuple([v] * self.size if self.size else v for v in (self.low, self.high))


@dataclass(frozen=True)
class Normal:
    """Gaussian with ``mean`` and standard deviation ``sigma``; ``size`` as for Uniform."""

    mean: float
    sigma: float
    size: int = 0

    def __post_init__(self) -> None:
        require(math.isfinite(self.mean), 'mean', 'must be finite')
        require(math.isfinite(self.sigma) and self.sigma >= 0.0, 'sigma',
                f'must be >= 0, got {self.sigma}')
        require(self.size >= 0, 'size', f'must be >= 0, got {self.size}')

    def sample(self, rng: np.random.Generator) -> Any:
        return np.asarray(rng.normal(self.mean, self.sigma, self.size or None)).tolist()

    def extremes(self) -> tuple[Any, ...]:
        return ([self.mean] * self.size if self.size else self.mean,)


@dataclass(frozen=True)
class Choice:
    """One of ``values`` (any YAML values), equally likely."""

    values: tuple[Any, ...]

    def __post_init__(self) -> None:
        require(len(self.values) > 0, 'values', 'must list at least one value')

    def sample(self, rng: np.random.Generator) -> Any:
        return copy.deepcopy(self.values[int(rng.integers(len(self.values)))])

    def extremes(self) -> tuple[Any, ...]:
        return self.values


@dataclass(frozen=True)
class Fixed:
    """Always ``value`` (a distribution slot kept fixed, e.g. while comparing campaigns)."""

    value: Any

    def sample(self, rng: np.random.Generator) -> Any:
        return copy.deepcopy(self.value)

    def extremes(self) -> tuple[Any, ...]:
        return (self.value,)


Distribution = Uniform | Normal | Choice | Fixed
DISTRIBUTIONS: dict[str, type] = {'uniform': Uniform, 'normal': Normal}


@dataclass(frozen=True)
class CampaignSpec:
    """A parsed scenario file (see the module docstring).

    :param name: the scenario's name (file stem), for reports.
    :param randomisation: the system's own draw settings; ``None``: no such draw.
    """

    system: str
    name: str = ''
    description: str = ''
    guidance: str = 'classical'
    seed: int = 0
    runs: int = 10
    fixed: Mapping[str, Any] = field(default_factory=dict)
    randomisation: Mapping[str, Any] | None = field(default_factory=dict)
    distributions: Mapping[str, Distribution] = field(default_factory=dict)

    def digest(self) -> str:
        """Hash of everything that sets the runs' results (not ``runs``, not the name)."""
        data = {'system': self.system, 'guidance': self.guidance, 'seed': self.seed,
                'fixed': self.fixed, 'randomisation': self.randomisation,
                'distributions': {k: [type(v).__name__, vars(v)]
                                  for k, v in sorted(self.distributions.items())}}
        return hashlib.sha256(json.dumps(data, sort_keys=True, default=list).encode()
                              ).hexdigest()[:16]

    def parameters(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """The fixed values with the dotted ``values`` written in (nested): a run's parameters,
        or those a system's ``validate`` checks a distribution's extreme with."""
        return merge(self.fixed, values)


@dataclass(frozen=True)
class RunSpec:
    """One run of a campaign: its index, seed, drawn values and how to run it.

    :param index: run number, 0-based.
    :param seed: the run's seed (63-bit); see :meth:`rng`.
    :param sampled: dotted parameter -> value drawn from the file's distributions.
    :param campaign: the scenario file.
    :param backend: ``inproc`` or ``ros``.
    :param run_dir: folder for this run's logs and bag ('' = the system needs none).
    :param record: record this run (ros backend) to ``run_dir/bag``.
    :param domain_id: ``ROS_DOMAIN_ID`` of the run's graph (ros backend); ``None``: a free
        one, picked (and claimed against the campaign's other runs) when the graph starts.
    """

    index: int
    seed: int
    sampled: Mapping[str, Any]
    campaign: CampaignSpec
    backend: str = 'inproc'
    run_dir: str = ''
    record: bool = False
    domain_id: int | None = None

    def rng(self, stream: int) -> np.random.Generator:
        """Independent generator ``stream`` of this run: 0 draws ``distributions``, systems
        use 1 and up."""
        return np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(stream,)))

    def parameters(self) -> dict[str, Any]:
        """The fixed values with the sampled ones written in (nested)."""
        return self.campaign.parameters(self.sampled)


def run_seed(campaign_seed: int, index: int) -> int:
    """Seed of run ``index``: ``SeedSequence(campaign_seed).spawn(index + 1)[index]``."""
    child = np.random.SeedSequence(campaign_seed, spawn_key=(index,))
    return int(child.generate_state(1, np.uint64)[0] >> np.uint64(1))


def draw(campaign: CampaignSpec, seed: int) -> dict[str, Any]:
    """The distributions' values for the run with ``seed``, in name order."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0,)))
    return {name: campaign.distributions[name].sample(rng)
            for name in sorted(campaign.distributions)}


def run_spec(campaign: CampaignSpec, index: int, **how: Any) -> RunSpec:
    """Run ``index`` of ``campaign`` (``how``: backend, run_dir, record, domain_id)."""
    seed = run_seed(campaign.seed, index)
    return RunSpec(index, seed, draw(campaign, seed), campaign, **how)


def merge(fixed: Mapping[str, Any], dotted: Mapping[str, Any]) -> dict[str, Any]:
    """``fixed`` (nested) with each ``a.b.c: value`` of ``dotted`` written into it; a number
    names an item of a fixed list (``locks.0.time``: the first lock's time)."""
    merged = copy.deepcopy(dict(fixed))
    for name, value in dotted.items():
        node = merged
        *parents, leaf = name.split('.')
        for depth, key in enumerate(parents):
            where = '.'.join(parents[:depth + 1])
            if isinstance(node, list):
                require(key.isdigit() and int(key) < len(node), f'distributions.{name}',
                        f'{".".join(parents[:depth])} is a fixed list of {len(node)} items; '
                        f'{key!r} is not the index of one')
                node = node[int(key)]
            else:
                node = node.setdefault(key, {})
            require(isinstance(node, (dict, list)), f'distributions.{name}',
                    f'{where} is fixed to a value, not a mapping or a list')
        require(isinstance(node, dict), f'distributions.{name}',
                f'{".".join(parents)} is a list: name one of its items')
        node[leaf] = value
    return merged


def parse_campaign(data: Any, name: str = '') -> CampaignSpec:
    """Validate a scenario file's mapping; a ValueError names the first bad field."""
    require(isinstance(data, dict), 'scenario', 'expected a mapping of ' + ', '.join(FILE_KEYS))
    unknown = sorted(set(data) - set(FILE_KEYS))
    require(not unknown, unknown[0] if unknown else '',
            f'unknown key (expected one of {", ".join(FILE_KEYS)})')
    require('system' in data, 'system', 'missing (e.g. system: motion_sync)')
    for key, kind in (('system', str), ('description', str), ('guidance', str)):
        require(isinstance(data.get(key, ''), kind), key,
                f'expected a string, got {data.get(key)!r}')
    check_count('seed', data.get('seed', 0), 0)
    check_count('runs', data.get('runs', 0), 0, MAX_RUNS)
    for key in ('fixed', 'distributions'):
        require(isinstance(data.get(key) or {}, dict), key,
                f'expected a mapping, got {data.get(key)!r}')
    randomisation = data.get('randomisation', {})
    require(randomisation is None or isinstance(randomisation, dict), 'randomisation',
            f'expected a mapping or null, got {randomisation!r}')
    distributions = {str(k): parse_distribution(v, f'distributions.{k}')
                     for k, v in (data.get('distributions') or {}).items()}
    known = {k: data[k] for k in ('description', 'guidance', 'seed', 'runs') if k in data}
    return CampaignSpec(system=data['system'], name=name, fixed=data.get('fixed') or {},
                        randomisation=randomisation, distributions=distributions, **known)


def parse_distribution(data: Any, path: str) -> Distribution:
    """``{dist: uniform|normal|choice|fixed, ...}`` -> a distribution; errors name ``path``."""
    kinds = ('uniform', 'normal', 'choice', 'fixed')
    require(isinstance(data, dict) and data.get('dist') in kinds, f'{path}.dist',
            f'expected {{dist: {"|".join(kinds)}, ...}}, got {data!r}')
    kind, rest = data['dist'], {k: v for k, v in data.items() if k != 'dist'}
    if kind in DISTRIBUTIONS:
        return from_dict(DISTRIBUTIONS[kind], rest, path)
    key = 'values' if kind == 'choice' else 'value'
    extra = sorted(set(rest) - {key})
    require(not extra, f'{path}.{extra[0] if extra else ""}', f'unknown key (expected {key})')
    require(key in rest, f'{path}.{key}', 'missing')
    if kind == 'fixed':
        return Fixed(rest['value'])
    require(isinstance(rest['values'], list), f'{path}.values',
            f'expected a list, got {rest["values"]!r}')
    try:
        return Choice(tuple(rest['values']))
    except ValueError as exc:
        raise ValueError(f'{path}.{exc}') from None

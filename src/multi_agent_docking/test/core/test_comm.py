"""Communication constraints of Table X: statistics of each effect on its own."""

from dataclasses import replace

import numpy as np
import pytest
import torch
from multi_agent_docking.core.comm import LINKS, PERFECT, CommConfig, CommLink

E, STEPS = 2000, 30


def _run(cfg: CommConfig, sent: torch.Tensor, seed: int = 0, steps: int = STEPS):
    """Heard positions (steps, E, links, 4) for a constant sent state."""
    link = CommLink(cfg, E, dt=0.1)
    gen = torch.Generator().manual_seed(seed)
    out = []
    for _ in range(steps):
        link.push(sent[..., :2], sent[..., 2:])
        p, v = link.receive(torch.randn(E, len(LINKS), 8, generator=gen, dtype=torch.float64),
                            torch.rand(E, len(LINKS), generator=gen, dtype=torch.float64))
        heard = torch.cat((p, v), -1)
        out.append(torch.stack([heard[:, i, j] for i, j in LINKS], 1))
    return torch.stack(out)


SENT = torch.tensor([[1.0, 2.0, 0.01, 0.02], [3.0, 4.0, 0.03, 0.04], [5.0, 6.0, 0.05, 0.06]],
                    dtype=torch.float64).expand(E, 3, 4)
TRUE = torch.stack([SENT[0, j] for _, j in LINKS])


def test_perfect_link_is_exact():
    assert torch.equal(_run(PERFECT, SENT, steps=3), TRUE.expand(3, E, -1, -1))


def test_white_noise_has_the_configured_sigma():
    heard = _run(replace(PERFECT, position_sigma=0.02, velocity_sigma=0.005), SENT, steps=1)
    error = (heard[0] - TRUE).reshape(-1, 4)
    sigma = np.array([0.02, 0.02, 0.005, 0.005])
    assert (np.abs(error.mean(0).numpy()) < 5 * sigma / np.sqrt(len(error))).all()
    np.testing.assert_allclose(error.std(0), sigma, rtol=0.05)


def test_quantisation_rounds_to_the_resolution():
    heard = _run(replace(PERFECT, position_sigma=0.02, position_quantization=0.01,
                         velocity_quantization=0.001), SENT, steps=1)
    pos = heard[0, ..., :2] / 0.01
    torch.testing.assert_close(pos, torch.round(pos), atol=1e-9, rtol=0)
    torch.testing.assert_close(heard[0, ..., 2:], TRUE[:, 2:].expand(E, -1, -1), atol=5e-4,
                               rtol=0)


def test_bias_random_walk_variance_grows_linearly_per_step():
    cfg = replace(PERFECT, position_sigma=0.02, bias_drift_fraction=0.5)
    heard = _run(cfg, SENT)
    error = (heard - TRUE)[..., 0]                   # (steps, E, links)
    # step k holds b_k (k steps of f sigma) + white noise sigma
    k = STEPS - 1
    expected = (0.5 * 0.02) ** 2 * k + 0.02 ** 2
    assert float(error[k].var()) == pytest.approx(expected, rel=0.05)


def test_dropout_holds_the_last_message_at_the_configured_rate():
    cfg = replace(PERFECT, position_sigma=0.02, dropout=0.1)
    heard = _run(cfg, SENT)
    held = (heard[1:] == heard[:-1]).all(-1)
    assert float(held.double().mean()) == pytest.approx(0.1, abs=0.01)


def test_delay_is_a_finite_buffer_of_sub_steps():
    link = CommLink(replace(PERFECT, delay=0.2), 1, dt=0.1)
    states = [torch.full((1, 3, 4), float(n), dtype=torch.float64) for n in range(5)]
    heard = []
    for state in states:
        link.push(state[..., :2], state[..., 2:])
        heard.append(float(link.receive(torch.zeros(1, 6, 8, dtype=torch.float64),
                                        torch.ones(1, 6, dtype=torch.float64))[0][0, 0, 1, 0]))
    assert heard == [0.0, 0.0, 0.0, 1.0, 2.0]     # two sub-steps late, the oldest while filling


def test_table_x_defaults():
    cfg = CommConfig()
    assert (cfg.position_sigma, cfg.velocity_sigma, cfg.position_quantization,
            cfg.velocity_quantization, cfg.bias_drift_fraction, cfg.delay, cfg.dropout) == (
        0.02, 0.005, 0.01, 0.001, 0.02, 0.2, 0.001)
    assert cfg.delay_substeps(0.1) == 2


@pytest.mark.parametrize(('field', 'value'), [('position_sigma', -1.0), ('dropout', 1.0),
                                              ('delay', float('nan'))])
def test_bad_comm_config_names_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        replace(PERFECT, **{field: value})

"""Actor files: weights only with their digest, round trip, and one clear error for a bad
file."""

import pytest
import torch
from multi_agent_docking.core.policy import (
    FORMAT,
    PolicyController,
    actor_digest,
    load_actor,
    make_actor,
    save_actor,
)


def test_round_trip_gives_the_same_actions(tmp_path):
    actors = [make_actor() for _ in range(3)]
    paths = []
    for i, actor in enumerate(actors):
        paths.append(save_actor(tmp_path / f'actor_{i}.pt', actor))
    obs = torch.randn(5, 3, 10)
    expected = PolicyController(actors)(obs)
    loaded = PolicyController.from_files(paths)(obs)
    torch.testing.assert_close(loaded, expected)
    assert loaded.abs().max() <= 1.0


def _write(path, state, digest=True):
    """``state`` as an actor file, with its digest (``digest=False``: a bare state dict)."""
    data = {'format': FORMAT, 'digest': actor_digest(state), 'actor': state} if digest else state
    torch.save(data, path)
    return path


def _edited(path):
    """One actor's weights under another actor's digest."""
    torch.save({'format': FORMAT, 'digest': actor_digest(make_actor().state_dict()),
                'actor': make_actor().state_dict()}, path)
    return path


@pytest.mark.parametrize(('make', 'message'), [
    (lambda p: p / 'missing.pt', 'no such file'),
    (lambda p: (p / 'junk.pt').write_bytes(b'not a torch file') and p / 'junk.pt',
     'not a torch weights file'),
    (lambda p: _write(p / 'list.pt', [1, 2], digest=False), 'expected an actor file'),
    (lambda p: _write(p / 'legacy.pt', make_actor().state_dict(), digest=False),
     'format is not'),
    (lambda p: _edited(p / 'edited.pt'), 'digest does not match'),
    (lambda p: _write(p / 'partial.pt', {k: v for k, v in make_actor().state_dict().items()
                                         if k != '4.bias'}), "missing tensor '4.bias'"),
    (lambda p: _write(p / 'shape.pt', {**make_actor().state_dict(),
                                       '0.weight': torch.zeros(256, 9)}), '0.weight has shape'),
    (lambda p: _write(p / 'nan.pt', {**make_actor().state_dict(),
                                     '2.bias': torch.full((256,), float('nan'))}),
     '2.bias contains NaN'),
])
def test_bad_policy_file_is_one_clear_error(tmp_path, make, message):
    path = make(tmp_path)
    with pytest.raises(ValueError, match=message) as info:
        load_actor(path)
    assert str(info.value).startswith('policy: ')



def test_an_actor_file_with_bytes_flipped_in_its_weights_is_refused(tmp_path):
    torch.manual_seed(0)
    actor = make_actor()
    path = save_actor(tmp_path / 'actor_0.pt', actor)
    data = bytearray(path.read_bytes())
    start = data.find(actor.state_dict()['2.weight'].numpy().tobytes()[:64])
    assert start > 0
    for i in range(start + 100, start + 2100):
        data[i] ^= 0x01
    path.write_bytes(bytes(data))
    assert torch.load(path, weights_only=True)['actor']['2.weight'].isfinite().all()
    with pytest.raises(ValueError, match='digest does not match'):
        load_actor(path)


def test_shipped_actors_load_with_their_metadata():
    import yaml
    from multi_agent_docking.campaign import shipped_policy
    folder = shipped_policy()
    PolicyController.from_files([folder / f'actor_{i}.pt' for i in range(3)])
    meta = yaml.safe_load((folder / 'policy.yaml').read_text())
    assert meta['frames'] > 0 and meta['wall_s'] > 0 and 'seed' in meta
    assert (folder / 'curve.png').is_file() and (folder / 'curve.csv').is_file()

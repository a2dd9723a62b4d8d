"""Actor files: weights only, round trip, and one clear error for a bad file."""

import pytest
import torch
from multi_agent_docking.core.policy import PolicyController, load_actor, make_actor


def test_round_trip_gives_the_same_actions(tmp_path):
    actors = [make_actor() for _ in range(3)]
    paths = []
    for i, actor in enumerate(actors):
        paths.append(tmp_path / f'actor_{i}.pt')
        torch.save(actor.state_dict(), paths[-1])
    obs = torch.randn(5, 3, 10)
    expected = PolicyController(actors)(obs)
    loaded = PolicyController.from_files(paths)(obs)
    torch.testing.assert_close(loaded, expected)
    assert loaded.abs().max() <= 1.0


def _write(path, state):
    torch.save(state, path)
    return path


@pytest.mark.parametrize(('make', 'message'), [
    (lambda p: p / 'missing.pt', 'no such file'),
    (lambda p: (p / 'junk.pt').write_bytes(b'not a torch file') and p / 'junk.pt',
     'not a torch weights file'),
    (lambda p: _write(p / 'list.pt', [1, 2]), 'expected a state dict'),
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



def test_shipped_actors_load_with_their_metadata():
    import yaml
    from multi_agent_docking.campaign import shipped_policy
    folder = shipped_policy()
    PolicyController.from_files([folder / f'actor_{i}.pt' for i in range(3)])
    meta = yaml.safe_load((folder / 'policy.yaml').read_text())
    assert meta['frames'] > 0 and meta['wall_s'] > 0 and 'seed' in meta
    assert (folder / 'curve.png').is_file() and (folder / 'curve.csv').is_file()

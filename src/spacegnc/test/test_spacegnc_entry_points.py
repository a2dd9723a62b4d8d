"""The entry-point groups the command is made of: every entry loads and is what its group says,
and an unknown campaign system is bad input naming the field."""

from __future__ import annotations

import argparse
from importlib.metadata import entry_points

import pytest
from spacegnc.cli import COMMANDS, CommandParser, main
from spacegnc.train import TRAINERS

SYSTEMS = 'spacegnc.systems'
LAUNCHERS = 'spacegnc.launchers'
#: What this workspace installs; a package may add more.
SHIPPED = {
    COMMANDS: {'bag', 'episode', 'launch', 'mc', 'policy', 'report', 'run', 'train'},
    SYSTEMS: {'docking', 'motion_sync'},
    TRAINERS: {'docking', 'motion_sync'},
    LAUNCHERS: {'docking'},
}


def subcommands(register) -> set[str]:
    """The subcommands ``register`` adds to an empty command."""
    parser = argparse.ArgumentParser(prog='spacegnc')
    commands = parser.add_subparsers(parser_class=CommandParser)
    register(commands)
    return set(commands.choices)


@pytest.mark.parametrize('group', sorted(SHIPPED))
def test_the_workspace_installs_every_entry_point(group):
    assert SHIPPED[group] <= set(entry_points(group=group).names)


@pytest.mark.parametrize('group', [COMMANDS, TRAINERS])
def test_each_register_adds_the_one_subcommand_of_its_name(group):
    for entry in entry_points(group=group):
        assert subcommands(entry.load()) == {entry.name}, entry


def test_each_system_loads_under_its_name_with_the_system_interface():
    for entry in entry_points(group=SYSTEMS):
        system = entry.load()
        assert system.name == entry.name
        assert system.columns and set(system.backends) <= {'inproc', 'ros'}
        assert system.batch_size >= 1
        assert callable(system.validate) and callable(system.run_batch)


def test_each_launcher_loads():
    assert all(callable(entry.load()) for entry in entry_points(group=LAUNCHERS))


def test_train_adds_its_trainers_once_chosen(capsys):
    with pytest.raises(SystemExit) as done:
        main(['train', '--help'])
    assert done.value.code == 0
    printed = capsys.readouterr().out
    assert all(name in printed for name in SHIPPED[TRAINERS])


def test_an_unknown_system_is_bad_input_naming_the_field(tmp_path, capsys):
    scenario = tmp_path / 'elsewhere.yaml'
    scenario.write_text('system: nope\n')
    assert main(['mc', str(scenario), '--runs', '1', '--out', str(tmp_path / 'out')]) == 2
    error = capsys.readouterr().err
    assert error.startswith("spacegnc: error: system: unknown system 'nope' (one of ")
    assert all(name in error for name in SHIPPED[SYSTEMS])

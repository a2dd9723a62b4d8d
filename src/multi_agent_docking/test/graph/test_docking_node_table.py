"""The docking graph starts its nodes through the episode graph's launcher: the command lines of
its node table (no process started)."""

from pathlib import Path

from multi_agent_docking.graph import DockingGraph

RUN = Path('/run')
EPISODE = f'episode_file:={RUN / "episode.yaml"}'


def commands(**options):
    graph = DockingGraph(None, RUN, domain_id=1, **options)
    return graph.commands(RUN / 'episode.yaml', RUN / 'result.json')


def test_the_recorder_links_one_guidance_per_chaser_then_the_plant():
    started = commands(record=Path('/bag'), node_params={'docking_plant': ('min_publishers:=4',)})
    assert started == [
        ('recorder', 'episode_bags', 'recorder',
         ['-p', 'output:=/bag', '-p', 'use_sim_time:=true']),
        ('comm_link', 'multi_agent_docking', 'comm_link', ['-p', EPISODE]),
        *(('docking_guidance_' + str(i), 'multi_agent_docking', 'docking_guidance',
           ['-p', EPISODE, '-p', f'agent:={i}', '-r', f'__node:=docking_guidance_{i}'])
          for i in range(3)),
        ('docking_plant', 'multi_agent_docking', 'docking_plant',
         ['-p', EPISODE, '-p', f'result_file:={RUN / "result.json"}', '-p', 'recorder:=recorder',
          '-p', 'min_publishers:=4']),
    ]


def test_without_a_recording_there_is_no_recorder_to_wait_for():
    started = commands()
    assert [label for label, *_ in started] == [
        'comm_link', 'docking_guidance_0', 'docking_guidance_1', 'docking_guidance_2',
        'docking_plant']
    assert started[-1][3] == ['-p', EPISODE, '-p', f'result_file:={RUN / "result.json"}']

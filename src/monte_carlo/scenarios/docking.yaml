# Paper 004, multi-agent docking: three chasers from Table IV's initial conditions, the trained
# MAPPO actors (or --guidance lqr), inter-agent links of Table X. 10 000 episodes in the paper.
# Variants with --set: perfect links 'comm=perfect'; the noise sweep of Table XI
# 'comm.position_sigma=0.1'; slow starts 'task.speed_range=0.001'; the fuel table XII
# 'spin_deg=0' (and, for the collision-agnostic LQR, 'stop_on_collision=false').
system: docking
description: paper 004, three chasers, Table X communication
guidance: mappo
seed: 0
runs: 10000
fixed: {}
randomisation: {}

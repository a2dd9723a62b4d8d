# Paper 000, robustness to the target's size: radius 50-150 cm (its inertia follows from the
# geometry), the grasp point on 60 % of that face.
system: motion_sync
description: paper 000 with the target radius in [0.5, 1.5] m
guidance: classical
seed: 0
runs: 40
fixed:
  duration: 420.0
randomisation:
  target_radius: [0.5, 1.5]

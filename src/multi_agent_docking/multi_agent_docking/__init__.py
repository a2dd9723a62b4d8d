"""Paper 004: three planar chasers docking to a spinning target (MAPPO, LQR, comm constraints)."""

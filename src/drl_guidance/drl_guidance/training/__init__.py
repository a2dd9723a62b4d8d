"""Training the motion-synchronisation policy: PPO (SB3) after an imitation warm start."""

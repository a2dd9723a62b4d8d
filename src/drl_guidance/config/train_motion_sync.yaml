# spacegnc train motion_sync: the settings of the shipped policy (drl_guidance.training.config
# documents every field; papers' values where they give one).
steps: 60000             # PPO environment steps of 0.3 s after the warm start
seed: 0
n_envs: 2                # one process each: both cores
episode_duration: 420.0  # s, as evaluated: late-episode states (the goal turned by omega_err t) are seen
checkpoint_every: 20000
ppo:
  learning_rate: 1.0e-5  # paper 000
  lr_schedule: constant
  n_steps: 1024          # per environment between updates
  batch_size: 256
  n_epochs: 10
  gamma: 0.95            # paper 002 Table 2
  gae_lambda: 0.99       # paper 002 Table 2
  clip_range: 0.2
  ent_coef: 0.01
  vf_coef: 0.5
  max_grad_norm: 0.5
  hidden: [300, 300, 300]
  log_std_init: -2.3     # std 0.1 of the action bound around the warm-started mean
imitation:
  rounds: 4              # DAgger rounds on the classical baseline (0: PPO from scratch)
  episodes_per_round: 8
  epochs: 30
  batch_size: 256
  learning_rate: 1.0e-3
randomisation:           # paper 000's draw, widened to the robustness cases' ranges
  omega_err_deg: [-0.5, 0.5]   # deg/s, target spin minus the base's synchronisation rate
  target_radius: [0.5, 1.5]    # m

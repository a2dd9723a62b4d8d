trained_by: spacegnc train post_grasp
seed: 13
ppo_timesteps: 61440
ppo_episodes: 42
wall_time_s: 1337.2
machine: x86_64, 2 cores
versions:
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
config:
  steps: 60000
  seed: 13
  n_envs: 2
  episode_duration: 420.0
  checkpoint_every: 20000
  ppo:
    learning_rate: 1.0e-05
    lr_schedule: constant
    n_steps: 1024
    batch_size: 256
    n_epochs: 10
    gamma: 0.95
    gae_lambda: 0.99
    clip_range: 0.2
    ent_coef: 0.01
    vf_coef: 0.5
    max_grad_norm: 0.5
    hidden:
    - 300
    - 300
    - 300
    log_std_init: -2.3
  imitation:
    rounds: 4
    episodes_per_round: 8
    epochs: 30
    batch_size: 256
    learning_rate: 0.001
  randomisation:
    joint_offset_deg: 15.0
    sphere_diameter: 0.5
    cone_aperture_deg: 30.0
    mass: null
    residual_spin_deg: 0.0
  failure:
    chance: 0.0
    joints:
    - 1
    - 2
    - 3
    - 4
    - 5
    - 6
    - 7
    latest: 0.0
    observe: false
  init_policy: ''
digest: sha256:fa66c05eef4abf47073240b6b8bacd1764431b5d27f375d8e08e938d891b27fb

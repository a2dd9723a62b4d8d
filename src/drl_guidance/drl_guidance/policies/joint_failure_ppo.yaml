trained_by: spacegnc train joint_failure
seed: 0
ppo_timesteps: 6144
ppo_episodes: 4
wall_time_s: 439.4
machine: x86_64, 2 cores
versions:
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
config:
  steps: 6144
  seed: 0
  n_envs: 2
  episode_duration: 420.0
  checkpoint_every: 5000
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
    rounds: 0
    episodes_per_round: 8
    epochs: 30
    batch_size: 256
    learning_rate: 0.001
  randomisation:
    omega_trg_deg:
    - -3.0
    - 3.0
    omega_err_deg:
    - -0.5
    - 0.5
    base_offset: 0.25
    joint_offset_deg: 15.0
    grasp_radius_fraction: 0.6
    target_radius:
    - 0.5
    - 1.5
  failure:
    chance: 0.5
    joints:
    - 1
    - 2
    - 3
    - 4
    - 5
    - 6
    - 7
    latest: 0.0
    observe: true
  init_policy: ppo
init_policy_digest: sha256:8c4b80123b81cafdc1fd09eaba529ec50433f9f77765a27326a9dd545fd8260e
digest: sha256:949aaaa8526192a8484e78c02f495dde01eed07b182f0174db98c3c4c95779ac

# spacegnc train joint_failure: paper 002's fine-tuning under joint failures, from the shipped
# motion-synchronisation policy (drl_guidance.training.config documents every field).
steps: 20000             # PPO environment steps of 0.3 s (paper 002: 2000 episodes, ~2.8 M)
seed: 0
n_envs: 2
episode_duration: 420.0
checkpoint_every: 5000
init_policy: ppo         # the shipped motion_sync policy ('ppo'), or a policy file
failure:
  chance: 0.5            # paper 002 Table 2 cases (b)/(c)
  joints: [1, 2, 3, 4, 5, 6, 7]   # case (b); case (c): [1, 5, 6, 7]
  latest: 0.0            # failure at t = 0 (the paper's); > 0: uniform in [0, latest] s
  observe: true          # the failed-joint one-hot in the observation (the paper's future work)
ppo:
  learning_rate: 1.0e-5  # paper 000
  lr_schedule: constant
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  gamma: 0.95            # paper 002 Table 2
  gae_lambda: 0.99       # paper 002 Table 2
  clip_range: 0.2
  ent_coef: 0.01
  vf_coef: 0.5
  max_grad_norm: 0.5
  hidden: [300, 300, 300]
  log_std_init: -2.3
imitation:
  rounds: 0              # no warm start: the actor starts from init_policy
randomisation:           # as the shipped policy was trained
  omega_err_deg: [-0.5, 0.5]
  target_radius: [0.5, 1.5]

# The short run actually made for issue 13 (CPU-starved machine): the shipped config's settings
# with a small budget. Not the paper's 3000 episodes.
steps: 4096
seed: 13
n_envs: 1
episode_duration: 420.0
checkpoint_every: 2048
ppo:
  learning_rate: 1.0e-5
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
  hidden: [300, 300, 300]
  log_std_init: -2.3
imitation:
  rounds: 2
  episodes_per_round: 4
  epochs: 30
  batch_size: 256
  learning_rate: 1.0e-3
randomisation: {}

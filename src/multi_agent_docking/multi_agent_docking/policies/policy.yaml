train_config:
  frames: 7500000
  seed: 0
  envs: 400
  steps_per_update: 128
  epochs: 4
  minibatch: 6400
  gamma: 0.99
  lmbda: 0.9
  clip: 0.14
  entropy: 0.001
  critic_coeff: 1.0
  max_grad_norm: 1.0
  eval_every: 2
  eval_episodes: 200
  init: lqr
  bc_steps: 1500
  reward_scale: 0.01
  stage_ends:
  - 800000
  - 1800000
  - 2500000
  - 7500000
  learning_rates:
  - 0.0003
  - 0.0003
  - 0.0003
  - 0.0003
seed: 0
frames: 7526400
wall_s: 2230.4
torch: 2.13.0+cpu
actors:
- actor_0.pt
- actor_1.pt
- actor_2.pt
curve: curve.csv
final:
  update: 147
  frames: 7526400
  wall_s: 2230.4
  stage: 4
  lr: 0.0003
  episodes: 1063
  train_reward: 357.04403594654906
  train_docked: 0.786453433678269
  train_collided: 0.21354656632173094
  eval_reward: 435.1485900878906
  eval_success: 0.95

train_config:
  frames: 16000000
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
  - 16000000
  learning_rates:
  - 0.0003
  - 0.0003
  - 0.0003
  - 0.0001
seed: 0
frames: 16025600
wall_s: 4296.8
torch: 2.13.0+cpu
actors:
- actor_0.pt
- actor_1.pt
- actor_2.pt
curve: curve.csv
final:
  update: 313
  frames: 16025600
  wall_s: 4296.8
  stage: 4
  lr: 0.0001
  episodes: 1062
  train_reward: 443.168924362197
  train_docked: 0.9265536723163842
  train_collided: 0.07250470809792843
  eval_reward: 478.0877380371094
  eval_success: 0.995

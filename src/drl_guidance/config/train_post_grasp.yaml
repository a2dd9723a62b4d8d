# spacegnc train post_grasp: paper 001's agent, trained on case 1 only (20 kg welded target) as
# the paper does, so that cases 2-4 measure generalisation (drl_guidance.training.config
# documents every field; the papers' values where they give one).
steps: 60000             # PPO environment steps of 0.3 s after the warm start
seed: 13
n_envs: 2                # one process each: both cores
episode_duration: 420.0  # s, paper 001's episode
checkpoint_every: 20000
ppo:
  learning_rate: 1.0e-5  # paper 000 / 002 Table 1
  lr_schedule: constant
  n_steps: 1024          # per environment between updates
  batch_size: 256
  n_epochs: 10
  gamma: 0.95            # paper 002 Table 2
  gae_lambda: 0.99       # paper 002 Table 2
  clip_range: 0.2        # paper 002 Table 2
  ent_coef: 0.01         # paper 002 Table 2
  vf_coef: 0.5
  max_grad_norm: 0.5
  hidden: [300, 300, 300]   # 3 x 300 tanh, actor and critic
  log_std_init: -2.3     # std 0.1 of the action bound around the warm-started mean
imitation:
  rounds: 4              # DAgger rounds on the classical baseline (0: PPO from scratch)
  episodes_per_round: 8
  epochs: 30
  batch_size: 256
  learning_rate: 1.0e-3
randomisation: {}        # paper 001's case 1: joints q_m0 +- 15 deg, goal ball 50 cm, cone 30 deg

algo: sac
env_id: DrillString-v0
env_kwargs:
  drive: z_torque
  control_dt: 0.1
  max_episode_steps: 300
# trained with drill-env 0.1: episodes ended at the first bit bounce, backward rotation was not modelled,
# and the observation had no off-bottom entry (the loader feeds the model these 18 entries)
trained_on: drill-env 0.1 (episodes ended at the first bit bounce; no backward rotation)
observation_names:
- top_drive_speed
- surface_torque
- hook_load_wob
- block_velocity
- rig_speed_setpoint
- prev_action_speed
- prev_action_wob
- nominal_speed
- nominal_wob
- speed_deviation_avg
- bit_speed_min
- bit_speed_mean
- bit_speed_max
- wob
- tob
- depth_of_cut
- bit_velocity
- stuck_fraction
seed: 0
total_timesteps: 1500000
n_envs: 8
vec_env: batched
policy: MlpPolicy
normalize:
  norm_obs: true
  norm_reward: true
  gamma: 0.99
policy_kwargs: dict(net_arch=[128, 128])
hyperparams:
  learning_rate: 0.0003
  buffer_size: 300000
  learning_starts: 2000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto_0.02
  target_entropy: -4.0
eval:
  freq: 37504
  episodes: 16
  seed: 5000
checkpoint_freq: 75000
final_eval:
  episodes: 20
  seed: 10000
time_limit_min: 28.0
device: cpu
torch_threads: 1
numba_threads: 1
source_config: configs/train/sac_ztorque.yaml
versions:
  python: 3.11.7
  numpy: 2.4.6
  torch: 2.13.0+cpu
  stable_baselines3: 2.9.2
  gymnasium: 1.4.0
  numba: 0.68.1
  drill_env: 0.1.0
  git_commit: 37b20098ea55620332d21e844fb48c80c0ea4c56
command: python train.py --algo sac --config configs/train/sac_ztorque.yaml --out
  runs/sac_ztorque --seed 0 --time-limit 28 --no-progress-bar
created: '2026-12-12T06:43:46'
sessions:
- started: '2026-12-12T06:43:47'
  start_timesteps: 0
  end_timesteps: 1113720
  wall_time_s: 1680.4
  env_steps_per_s: 662.8
  finished: true
  stopped_by: time_limit
num_timesteps: 1113720

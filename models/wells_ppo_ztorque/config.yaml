algo: ppo
env_id: DrillStringWells-v0
env_kwargs:
  drive: z_torque
  control_dt: 0.1
  max_episode_steps: 300
  well_pool: 256
  well_pool_seed: 0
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
- off_bottom_fraction
- well_length
- well_pipe_impedance
- well_f1
- well_bha_weight
- well_bit_radius
seed: 0
total_timesteps: 10000000
n_envs: 32
vec_env: batched
policy: MlpPolicy
normalize:
  norm_obs: true
  norm_reward: true
  gamma: 0.99
policy_kwargs: dict(log_std_init=-1.0, net_arch=dict(pi=[128, 128], vf=[128, 128]))
hyperparams:
  n_steps: 128
  batch_size: 512
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.0001
  clip_range: 0.1
  target_kl: 0.02
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
eval:
  freq: 131072
  episodes: 16
  seed: 5000
  env_kwargs:
    well_pool: 16
    well_pool_seed: 1
checkpoint_freq: 500000
final_eval:
  enabled: true
  episodes: 20
  seed: 10000
time_limit_min: 36.0
device: cpu
torch_threads: 1
numba_threads: 1
source_config: configs/train/wells_ppo_ztorque.yaml
versions:
  python: 3.11.7
  numpy: 2.4.6
  torch: 2.13.0+cpu
  stable_baselines3: 2.9.2
  gymnasium: 1.4.0
  numba: 0.68.1
  drill_env: 0.2.0
  git_commit: fe6bfb4b5c9ace00202748e76ab38b7058a749b9
command: 'python train.py --algo ppo --env-id DrillStringWells-v0 --config configs/train/wells_ppo_ztorque.yaml
  --eval-env-kwargs ''{"well_pool": 16, "well_pool_seed": 1}'' --out runs/wells_ppo_ztorque
  --time-limit 36 --no-progress-bar --eval-freq 131072'
created: '2026-12-18T11:33:49'
sessions:
- started: '2026-12-18T11:33:53'
  start_timesteps: 0
  end_timesteps: 10002432
  wall_time_s: 1491.9
  env_steps_per_s: 6704.6
  finished: true
  stopped_by: total_timesteps
num_timesteps: 10002432

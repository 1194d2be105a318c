# a rig liraco has no built-in layout for
radar:
  folder: scans
  extension: .png
  form: bare
  azimuths: rows
  time: file-name-ns
  stamp_in_sweep: start
  sweep_period_s: 0.5
  first_azimuth_deg: 90
  resolution_m: 0.05
  range_offset_m: 0
  bin_centre_fraction: 0.5
lidar:
  folder: clouds
  extension: .pcd
  format: pcd
  time: file-name-us
  spin_rate_hz: 20
mount: identity
ground_truth:
  format: boreas-4x4
  files: [truth.txt]

# The NASA Glenn rig's measured transfer functions Gamma_x, Gamma_y (docs/model.md §9)
# instead of the constant 0.4 / 0.2 Pa/g. Covers the first five mesh harmonics
# at 4875 rpm only (2275-11375 Hz). Use with:
#   --config launch-configs/nasa_glenn.yaml --config launch-configs/nasa_rig_transfer.yaml
# The CSV path is relative to this file's folder.
/**:
  ros__parameters:
    acoustics:
      transfer_function_file: nasa_rig_transfer.csv

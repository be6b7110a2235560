# Test parameters: the package defaults except what the test needs.
use_mag: false      # [-] the rostest feeds no magnetometer
expected_rate: 200  # [Hz] rate the test publishes at
stale_timeout: 1.0  # [s]
accel_noise_sigma: 0.4  # [m/s^2] not the default: the reconfigure server must be seeded with it
typo_check_parameter: 1  # deliberately unknown: the node must report it

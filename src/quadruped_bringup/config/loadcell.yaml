# loadcell_bridge (quadruped_loadcell): Arduino Nano + HX711 at the handle, framed raw samples over USB
# serial. Private namespace. Force published on /loadcell/force (geometry_msgs/WrenchStamped, frame
# frame_id, force.x = push along +x [N]), handle button on /loadcell/button, saturation on
# /loadcell/saturated; /loadcell/tare re-zeroes the offset.
port: /dev/ttyUSB0             # [-] serial device of the Nano (a /dev/serial/by-id/ path is steadier)
baud: 115200                   # [baud] must match the firmware (BAUD_UBRR in firmware/loadcell.c)
frame_id: loadcell_link        # [-] frame of /loadcell/force (URDF link at the handle)
rate_sps: 80                   # [Hz] HX711 output rate requested from the firmware: 80 or 10 (RATE pin)
gain: 128                      # [-] HX711 channel A gain requested: 128 or 64
command_retry: 1.0             # [s] resend rate/gain while the firmware reports another setting
open_grace: 2.5                # [s] after opening the port: the Nano auto-resets and its bootloader runs
                               #     (~2 s); bad bytes are not counted as errors and nothing is stale then
clock_max_drift: 0.01          # [s/s] largest rate error of the Nano's clock against the host (resonator
                               #     +-0.5 %); the stamp alignment follows drifts up to this
silence_reopen: 3.0            # [s] an open port silent this long is reopened (resets the Nano); 0: never
reopen_min: 0.2                # [s] first retry delay after the port failed or vanished (then doubles)
reopen_max: 5.0                # [s] longest retry delay
stale_warn: 0.3                # [s] diagnostics WARN when the newest sample is older
stale_error: 1.0               # [s] diagnostics ERROR when the newest sample is older
tare_duration: 1.0             # [s] /loadcell/tare averages the counts over this window
tare_max_spread: 1.0           # [N] /loadcell/tare refuses when the readings spread more (handle moving)
# counts -> newtons: force = sign * scale * (counts_at_gain_128 - offset). Measure with
# `rosrun quadruped_loadcell calibrate --mass KG` (quadruped_loadcell README, "Calibration").
calibration:
  scale: 1.0e-4                # [N/count] nominal: 20 kg cell, 1 mV/V, 4.3 V excitation, gain 128
  offset: 0.0                  # [counts] reading at no load; /loadcell/tare replaces it at run time
  sign: 1                      # [-] +1 or -1: makes a push along loadcell_link +x positive

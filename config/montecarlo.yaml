# rvdsim Monte Carlo campaign: the nominal mission under the thesis' five
# dispersion classes (thesis §4.2.3, §4.3). Format and meaning of every key:
# docs/montecarlo.md. The thesis gives no numbers for its bounds; the values
# below are ours, each with its reason in docs/montecarlo.md.
#
# Every run also gets its own sim.seed, so everything the models draw per run
# from their streams is dispersed too: thruster magnitude bias and mounting
# misalignment, wheel axis misalignment and inertia/torque scale, every sensor
# bias, scale factor, misalignment and the star tracker's mounting error.
#
# Dispersions act on the truth; the flight software keeps the as-designed
# values of the scenario (docs/montecarlo.md, "What the flight software knows").

campaign:
  name: montecarlo
  scenario: nominal.yaml      # relative to this file
  seed: 2026
  runs: 1000
  set:                        # fixed overrides of the scenario, before the dispersions
    # Nominal mounting of the sensors whose place is dispersed below (the
    # values of the suggested suite, docs/sensors.md), written out so that
    # the dispersions have a value to add to.
    - "sensors.radio_finder.position_BG_m=[0.0, -0.5, -0.5]"
    - "sensors.radio_finder.mounting_rotation_deg=[0, 0, 0]"
    - "sensors.lidar.position_BG_m=[0.0, 0.5, -0.5]"
    - "sensors.lidar.mounting_rotation_deg=[0, 0, 0]"
    - "sensors.camera.position_BG_m=[0, 0, 0]"
    - "sensors.camera.mounting_rotation_deg=[0, 0, 0]"
    - "sensors.imu.position_BG_m=[-1.5, 0.2, 0.3]"
    - "sensors.star_tracker.mounting_rotation_deg=[0, -90, 0]"
    # Thruster mounting positions: each thruster off by N(0, 5 mm) per axis,
    # drawn per run from sim.seed (a stream of its own).
    - "actuators.rcs.errors.position_bias_sigma_m=0.005"

dispersions:
  orbital:                    # initial state of chaser and target
    - path: chaser.initial.r_CT_H_m          # S0, Hill frame
      distribution: truncated_normal
      sigma: [100.0, 50.0, 50.0]             # m: V-bar, H-bar, R-bar
      min: [-300.0, -150.0, -150.0]
      max: [300.0, 150.0, 150.0]
    - path: chaser.initial.v_offset_CT_H_mps # injection error on the natural drift
      distribution: direction
      apply: set
      magnitude: {distribution: uniform, min: 0.0, max: 0.02}   # m/s
    - path: chaser.initial.attitude_error_deg
      distribution: rotation                 # a small rotation after the nominal error
      angle_deg: {distribution: uniform, min: 0.0, max: 5.0}
    - path: chaser.initial.rate_error_deg_s
      distribution: uniform
      min: -0.02                             # deg/s, each axis
      max: 0.02
    - path: orbit.radius_m                   # target altitude 500 +- 6 km
      distribution: truncated_normal
      sigma: 2000.0
      min: -6000.0
      max: 6000.0
    - path: orbit.inclination_deg
      distribution: truncated_normal
      sigma: 0.1
      min: -0.3
      max: 0.3
    - path: orbit.arg_latitude_deg           # where on its orbit the target starts
      distribution: uniform
      min: -180.0
      max: 180.0
    - path: orbit.eccentricity               # the target's orbit need not be circular
      distribution: uniform
      apply: set
      min: 0.0
      max: 0.0005
    - path: orbit.arg_perigee_deg
      distribution: uniform
      apply: set
      min: 0.0
      max: 360.0
    - path: target.attitude_oscillation.phase_deg
      distribution: uniform
      apply: set
      min: [0.0, 0.0, 0.0]
      max: [360.0, 360.0, 360.0]

  configuration:              # mass properties and aerodynamics
    - path: chaser.mass_kg                   # wet mass (the thesis' example: 3064 kg)
      distribution: truncated_normal
      sigma: 30.0
      min: -90.0
      max: 90.0
    - path: chaser.dry_mass_kg               # 2800 kg nominal: the propellant load varies with both
      distribution: truncated_normal
      sigma: 10.0
      min: -30.0
      max: 30.0
    - path: chaser.inertia_kgm2              # every element scaled by (1 + x)
      distribution: truncated_normal
      apply: scale
      sigma: 0.03
      min: -0.09
      max: 0.09
    - path: chaser.com_BG_m
      distribution: truncated_normal
      sigma: 0.02                            # m, each axis
      min: -0.06
      max: 0.06
    - path: chaser.drag_coefficient
      distribution: truncated_normal
      sigma: 0.1
      min: -0.3
      max: 0.3
    - path: chaser.srp_reflectivity_cr
      distribution: uniform
      min: -0.2
      max: 0.2
    - path: target.mass_kg
      distribution: truncated_normal
      sigma: 50.0
      min: -150.0
      max: 150.0
    - path: target.drag_coefficient
      distribution: truncated_normal
      sigma: 0.1
      min: -0.3
      max: 0.3

  actuators:                  # common to all thrusters / wheels; per unit from sim.seed
    - path: actuators.rcs.thrust_N           # thrust bias of the whole set, factor (1 + x)
      distribution: truncated_normal
      apply: scale
      sigma: 0.02
      min: -0.06
      max: 0.06
    - path: actuators.rcs.isp_s              # nozzle performance
      distribution: truncated_normal
      apply: scale
      sigma: 0.02
      min: -0.06
      max: 0.06
    - path: actuators.wheels.inertia_kgm2    # wheel inertia
      distribution: truncated_normal
      apply: scale
      sigma: 0.02
      min: -0.06
      max: 0.06

  sensors:                    # mounting; biases come from sim.seed
    - path: sensors.radio_finder.position_BG_m
      distribution: truncated_normal
      sigma: 0.005
      min: -0.015
      max: 0.015
    - path: sensors.radio_finder.mounting_rotation_deg
      distribution: rotation
      angle_deg: {distribution: uniform, min: 0.0, max: 0.1}
    - path: sensors.lidar.position_BG_m
      distribution: truncated_normal
      sigma: 0.005
      min: -0.015
      max: 0.015
    - path: sensors.lidar.mounting_rotation_deg
      distribution: rotation
      angle_deg: {distribution: uniform, min: 0.0, max: 0.1}
    - path: sensors.camera.position_BG_m
      distribution: truncated_normal
      sigma: 0.002
      min: -0.006
      max: 0.006
    - path: sensors.camera.mounting_rotation_deg
      distribution: rotation
      angle_deg: {distribution: uniform, min: 0.0, max: 0.05}
    - path: sensors.imu.position_BG_m
      distribution: truncated_normal
      sigma: 0.005
      min: -0.015
      max: 0.015
    - path: sensors.star_tracker.mounting_rotation_deg   # on top of its per-run mounting error
      distribution: rotation
      angle_deg: {distribution: uniform, min: 0.0, max: 0.1}

  buffers:                    # delay lengths (thesis §4.1 input and output buffers)
    - path: sim.actuator_delay_steps
      distribution: uniform_integer
      apply: set
      min: 1
      max: 3
    - path: sensors.gps.delay_s              # nominal 1.0 s
      distribution: uniform
      apply: set
      min: 0.5
      max: 1.5
      round_to: 0.01                         # whole base steps
    - path: sensors.imu.delay_s              # nominal 10 ms: 10, 20 or 30 ms
      distribution: uniform
      apply: set
      min: 0.005
      max: 0.035
      round_to: 0.01
    - path: sensors.star_tracker.delay_s     # nominal 100 ms
      distribution: uniform
      apply: set
      min: 0.05
      max: 0.2
      round_to: 0.01
    - path: sensors.radio_finder.delay_s     # nominal 100 ms
      distribution: uniform
      apply: set
      min: 0.05
      max: 0.2
      round_to: 0.01
    - path: sensors.lidar.delay_s            # nominal 100 ms
      distribution: uniform
      apply: set
      min: 0.05
      max: 0.2
      round_to: 0.01
    - path: sensors.camera.delay_s           # nominal 500 ms
      distribution: uniform
      apply: set
      min: 0.3
      max: 0.8
      round_to: 0.01

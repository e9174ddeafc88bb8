campaign:
  scenario: ../../config/nominal.yaml
  seed: 1
  runs: 3
dispersions:
  configuration:
    - path: chaser.mass_kg
      distribution: normal
      sigma: -3

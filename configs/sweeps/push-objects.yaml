# The paper's Fig. 11 as distributions: each paper box pushed to goals 10-25 cm from the demo's
# start, turned by up to +-30 deg, without and with a poke (0.1 N s sideways at 10 s, 25 cm/s on
# the ice tea box, like the human poke of Fig. 11d). `make figures` runs it.
base: ../trials/push-icetea.yaml
trials: 5
seed: 0
resample: {reachable: [goal]}
vary:
  object: {grid: [../objects/icetea.yaml, ../objects/coffee.yaml, ../objects/cereal.yaml]}
  perturbations: {grid: [[], [{time: 10.0, impulse: [0.0, 0.1], point: [0.02, 0.0]}]]}
  goal:
    relative:
      to: start
      distance: [0.10, 0.25]                               # m
      heading: [-3.141592653589793, 3.141592653589793]     # rad, table frame
      turn: [-0.5235987755982988, 0.5235987755982988]      # rad: +-30 deg

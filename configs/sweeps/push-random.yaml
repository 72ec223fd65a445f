# The Control issue's push benchmark (bench/push.py, make bench-push) as a sweep: 200 pushes of
# the paper's three boxes in turn, from a random start in the 0.4 x 0.6 m patch in front of the
# arm, any orientation, to a goal 5-30 cm away in any direction, turned by up to +-60 deg. A draw
# is redrawn until the trial is valid (on the table, clear of the fingertip's home position) and
# the arm reaches every face of the box at the start and at the goal. `make sweep-push` runs it.
base: ../trials/push-icetea.yaml       # time_limit 120 s, default sensor noise, nominal beliefs
trials: 200
seed: 0
resample: {reachable: [start, goal]}
vary:
  object: {cycle: [../objects/icetea.yaml, ../objects/coffee.yaml, ../objects/cereal.yaml]}
  start: {uniform: {low: [0.40, -0.30, -3.141592653589793], high: [0.80, 0.30, 3.141592653589793]}}
  goal:
    relative:
      to: start
      distance: [0.05, 0.30]                               # m
      heading: [-3.141592653589793, 3.141592653589793]     # rad, table frame
      turn: [-1.0471975511965976, 1.0471975511965976]      # rad: +-60 deg

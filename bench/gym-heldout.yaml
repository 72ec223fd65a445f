# Held-out episodes of the Gymnasium environment (bench/gym_expert.py, make bench-gym-expert): the
# objects of bench/objects/ (none of them shipped, none used in tuning), one drawn per episode, from a random
# start in the 0.4 x 0.6 m patch in front of the arm, any orientation, to a goal 5-30 cm away in any
# direction, turned by up to +-60 deg, both where the arm reaches every face (push-random's draw).
base: ../configs/trials/push-icetea.yaml
trials: 1
seed: 0
resample: {reachable: [start, goal]}
vary:
  object:
    choice:
      - objects/flat-box.yaml
      - objects/heavy-grippy.yaml
      - objects/irregular-hexagon.yaml
      - objects/light-slippery.yaml
      - objects/long-box.yaml
      - objects/pentagon.yaml
      - objects/small-grippy.yaml
      - objects/square-box.yaml
      - objects/thin-bar.yaml
  start: {uniform: {low: [0.40, -0.30, -3.141592653589793], high: [0.80, 0.30, 3.141592653589793]}}
  goal:
    relative:
      to: start
      distance: [0.05, 0.30]                               # m
      heading: [-3.141592653589793, 3.141592653589793]     # rad, table frame
      turn: [-1.0471975511965976, 1.0471975511965976]      # rad: +-60 deg

# 200 pushes from the default start to random goals, over the paper's three objects and four
# camera rates (grids multiply: 4 rates x 200 sampled trials).
base: ../trials/push-icetea.yaml
trials: 200
seed: 0
vary:
  goal: {uniform: {low: [0.60, -0.20, -0.5], high: [0.80, 0.10, 0.5]}}
  object: {choice: [../objects/icetea.yaml, ../objects/coffee.yaml, ../objects/cereal.yaml]}
  robot.sensors.camera.rate: {grid: [1, 5, 15, 30]}

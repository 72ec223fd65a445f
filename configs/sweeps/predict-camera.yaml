# Prediction error against the camera's rate: the paper's Fig. 6 question (how far does the
# prediction drift between camera poses?) as a curve. The scripted push of predict-icetea (the
# finger pushes 12 cm at 2 cm/s near the centre line, so the box also turns) of each paper box in
# turn, the box placed up to 2 cm either side of the finger's line and turned by up to 3 deg; each
# sample runs with both predictors at each camera rate (the same pushes, so the curves compare
# pair by pair). `make sweep-camera` runs it; `pushcli report DIR --by predictor.type` draws it.
base: ../trials/predict-icetea.yaml
trials: 9
seed: 0
vary:
  robot.sensors.camera.rate: {grid: [1, 5, 15, 30]}    # Hz
  predictor.type: {grid: [fused, paper]}
  object: {cycle: [../objects/icetea.yaml, ../objects/coffee.yaml, ../objects/cereal.yaml]}
  start: {uniform: {low: [0.55, 0.04, -0.05], high: [0.55, 0.08, 0.05]}}   # m, m, rad

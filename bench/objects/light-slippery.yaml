# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object.
name: light-slippery
shape: {type: rectangle, size: [0.05, 0.05]}
height: 0.1
mass: 0.1
friction:
  table: {static: 0.15, kinetic: 0.12}
  finger: {static: 0.5, kinetic: 0.4}

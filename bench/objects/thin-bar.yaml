# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object.
name: thin-bar
shape: {type: rectangle, size: [0.05, 0.2]}
height: 0.05
mass: 1.5
friction:
  table: {static: 0.2, kinetic: 0.17}
  finger: {static: 0.7, kinetic: 0.55}

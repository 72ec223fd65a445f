# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object.
name: heavy-grippy
shape: {type: rectangle, size: [0.2, 0.12]}
height: 0.2
mass: 2.0
friction:
  table: {static: 0.9, kinetic: 0.75}
  finger: {static: 0.9, kinetic: 0.7}

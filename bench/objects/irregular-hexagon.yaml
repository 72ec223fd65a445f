# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object.
name: irregular-hexagon
shape: {type: polygon, vertices: [[0.072241, -0.002911], [0.042241, 0.057089], [-0.027759, 0.062089], [-0.072759, 0.007089], [-0.047759, -0.052911], [0.032241, -0.062911]]}
height: 0.06
mass: 0.15
friction:
  table: {static: 0.7, kinetic: 0.6}
  finger: {static: 0.45, kinetic: 0.4}

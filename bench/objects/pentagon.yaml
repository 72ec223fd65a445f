# Evaluation object for exploration (bench/explore.py): not shipped, not a paper object.
name: pentagon
shape: {type: polygon, vertices: [[0.05732, 0.01773], [0.00085, 0.05999], [-0.0568, 0.01935], [-0.03595, -0.04804], [0.03458, -0.04904]]}
height: 0.1
mass: 0.8
friction:
  table: {static: 0.5, kinetic: 0.42}
  finger: {static: 0.6, kinetic: 0.5}

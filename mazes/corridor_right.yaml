# Corridor challenge: 1 m corridor, first exit on the right 5 m ahead.
# Built by tools/gen_maze.py --bundled.
name: corridor_right
image: corridor_right.pgm
resolution: 0.025
origin: [-0.55, -0.55, 0.0]
occupied_thresh: 0.65
free_thresh: 0.196
negate: 0
spawn: [0.5, 0.5, 1.570796327]

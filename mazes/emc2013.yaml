# EMC 2013-style maze, 8x8 m, 1 m cells, 0.1 m walls; the grey dot is the
# spawn. Built by tools/gen_maze.py --bundled from its EMC2013_GRID.
name: emc2013
image: emc2013.pgm
resolution: 0.025
origin: [-0.55, -0.55, 0.0]
occupied_thresh: 0.65
free_thresh: 0.196
negate: 0

# EMC-like maze, 7 x 7 m: a start room of 2.3 x 4.2 m, a second room,
# corridors 0.7-1.6 m, walls 0.05-0.2 m thick, one loop, the exit off a corridor.
# Built by tools/gen_maze.py --bundled, as
# tools/gen_maze.py --emc --rows 5 --cols 5 --seed 7 --rooms 2-2 --exit-from corridor --loops 1 --format map
name: emc_rooms
image: emc_rooms.pgm
resolution: 0.025
origin: [-0.6, -1.975, 0.0]
occupied_thresh: 0.65
free_thresh: 0.196
negate: 0
spawn: [6.056, 5.099, 1.39452849]

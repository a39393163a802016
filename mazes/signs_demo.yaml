# A 5 x 5 maze with arrow signs at the crossings of the way out and beside the mouth it leaves
# its open area by (the Vision node's demo).
# generated: tools/gen_maze.py --rows 5 --cols 5 --loops 1 --seed 8 --signs -o mazes/signs_demo.yaml
name: signs_demo
cell_size_m: 1.0
wall_thickness_m: 0.1
grid: |
  o---o---o   o---o---o
  |       |           |
  o   o   o---o   o   o
  |   |       |   |   |
  o   o---o   o---o   o
  |       |   |       |
  o   o   o   o   o   o
  |   |   |   |       |
  o---o   o   o   o   o
  | >     |       |   |
  o---o---o---o---o---o
signs:
  - {cell: [2, 0], wall: west, points: right, size_m: 0.3}
  - {cell: [3, 3], wall: west, points: right, size_m: 0.3}
  - {cell: [2, 4], wall: east, points: left, size_m: 0.3}
  - {cell: [0, 3], wall: north, points: left, size_m: 0.3}
  - {cell: [1, 4], wall: east, points: left, size_m: 0.3}

# Imported with cdp-sim import-ros from the ROS map_server map depot.yaml:
#   image depot.pgm, 604 x 307 pixels of 0.05 m, mode trinary, negate 0, occupied_thresh 0.65, free_thresh 0.25, origin [0, 0, 0]
#   cells of 0.8 m; kept 529 free cells, dropped 0 other free regions (0 cells); 0 of all the regions line a quarter of the image's edge (the outside)
name: depot
description: >
  Imported from the ROS map_server map depot.yaml (604 x 307 pixels of 0.05 m) with 0.8 m cells.
  Cell [row, col] has its centre at x = 0.4 + 0.8 col, y = 15.6 - 0.8 row in the map frame.
  The map has no labels: every blocked cell is wall, the start areas are far apart and the
  hiding spots were chosen where few cells see them. Move them or add objects by hand.
cell_size: 0.8
# 4 times the steps from the seeker's start to the farthest cell, at least the paper's 100
step_limit: 150
connectivity: 8
field_of_view:
  angle: 90
  range: 8
legend:
  ".": floor
  "#": wall
  "h": {spawn: hider}
  "s": {spawn: seeker}
grid: |
  ######################################
  #######..#.......###.....##.#..##..#.#
  #sss.................................#
  #sss............##..#.#..#.#..##.....#
  #sss............###..................#
  #........#......###........##.....####
  #................#..#.#..#.#..##..####
  #....................................#
  #....................................#
  #....................................#
  #...................#.#..#.#..##.....#
  #....................................#
  #................####.#########.##...#
  #................####.#########.##...#
  #........#........###.##...##........#
  #........#........###.##.######.##...#
  #.................###.##.######.##hhh#
  #.................##..............hhh#
  #.................................hhh#
  ######################################
# Chosen by occlusion (the visibility score: how many playable cells see the spot within the
# view range) and spread apart; each name says where on the grid the spot is.
hiding_spots:
  - name: south-east
    cell: [14, 26]  # seen from 2 cells
  - name: south-east-2
    cell: [14, 29]  # seen from 7 cells
  - name: north-east
    cell: [1, 36]  # seen from 12 cells
  - name: north
    cell: [1, 20]  # seen from 23 cells
  - name: south-west
    cell: [18, 1]  # seen from 57 cells
  - name: north-west
    cell: [1, 8]  # seen from 61 cells
  - name: south
    cell: [14, 17]  # seen from 61 cells

# Imported with cdp-sim import-ros from the ROS map_server map map.yaml:
#   image map.pgm, 384 x 384 pixels of 0.05 m, mode trinary, negate 0, occupied_thresh 0.65, free_thresh 0.196, origin [-10, -10, 0]
#   cells of 0.2 m; kept 421 free cells, dropped 0 other free regions (0 cells); 0 of all the regions line a quarter of the image's edge (the outside)
name: tb3-world
description: >
  Imported from the ROS map_server map map.yaml (384 x 384 pixels of 0.05 m) with 0.2 m cells.
  Cell [row, col] has its centre at x = -2.7 + 0.2 col, y = 2.5 - 0.2 row in the map frame.
  The map has no labels: every blocked cell is wall, the start areas are far apart and the
  hiding spots were chosen where few cells see them. Move them or add objects by hand.
cell_size: 0.2
# 4 times the steps from the seeker's start to the farthest cell, at least the paper's 100
step_limit: 100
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
  ###########################
  #########sss........#######
  ########ssss........#######
  ######..ssss.........######
  #####..................####
  #####...................###
  ####....##...##....##...###
  ###....###...##...###....##
  ###.....##...##....##....##
  ##........................#
  ##........................#
  #.........................#
  #......###...##...###....##
  #......###...##...##.....##
  #.........................#
  ##........................#
  ##........................#
  ###.....##...##....##....##
  ###....###...##...###....##
  ####....................###
  #####...................###
  #####..................####
  ########.........hhh.######
  ########.........hhh#######
  #########........hhh#######
  ###########################
# Chosen by occlusion (the visibility score: how many playable cells see the spot within the
# view range) and spread apart; each name says where on the grid the spot is.
hiding_spots:
  - name: north-west
    cell: [6, 7]  # seen from 39 cells
  - name: north-east
    cell: [7, 21]  # seen from 48 cells
  - name: south-west
    cell: [21, 5]  # seen from 51 cells
  - name: east
    cell: [14, 25]  # seen from 57 cells
  - name: west
    cell: [14, 1]  # seen from 66 cells
  - name: east-2
    cell: [17, 18]  # seen from 69 cells
  - name: north
    cell: [7, 15]  # seen from 76 cells

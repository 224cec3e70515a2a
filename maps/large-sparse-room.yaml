name: large-sparse-room
description: >
  A 9 m by 9 m room (30 x 30 cells inside the walls) with exactly the same fifteen objects (same
  symbols, names and footprints) and the same seven hiding spots as medium-dense-room, at the same
  relative places, but with wider open spaces between them. Objects that stand against or one cell
  from a wall in the medium room keep that gap here. Models the large-sparse-room environment of
  the paper. The hider starts in the north-west corner and the seeker on the east wall.
cell_size: 0.3
connectivity: 8
field_of_view:
  angle: 90
  range: 8
legend:
  ".": floor
  "#": wall
  "h": {spawn: hider}
  "s": {spawn: seeker}
  "B": {object: bookshelf}
  "N": {object: kitchen-counter}
  "F": {object: fridge}
  "T": {object: dining-table}
  "D": {object: desk}
  "A": {object: armchair}
  "U": {object: sofa}
  "K": {object: coffee-table}
  "V": {object: tv-stand}
  "X": {object: boxes}
  "C": {object: cabinet}
  "P": {object: plant}
  "W": {object: bin}
  "I": {object: shelf}
  "R": {object: printer}
grid: |
  ################################
  #hhh.....B.........NNNNNN....FF#
  #hhh.....B...................FF#
  #hhh.....B.....................#
  #........B.....................#
  #........B...........RR........#
  #........B...........RR........#
  #..............................#
  #...........................CC.#
  #...........................CC.#
  #..............TTTT............#
  #..............TTTT............#
  #..............TTTT............#
  #DD............................#
  #DD............................#
  #DD.......VVVV..............sss#
  #DD.........................sss#
  #...........................sss#
  #.........KKK..................#
  #.........KKK..................#
  #......................I.......#
  #......................I.......#
  #........UUUUUU...AA...I.......#
  #........UUUUUU...AA...I.......#
  #..............................#
  #..............................#
  #..............................#
  #..............................#
  #XXX........................PP.#
  #XXX........................PP.#
  #...............W..............#
  ################################
hiding_spots:
  - name: behind-bookshelf
    cell: [2, 10]
    object: bookshelf
  - name: beside-fridge
    cell: [1, 28]
    object: fridge
  - name: behind-cabinet
    cell: [9, 30]
    object: cabinet
  - name: beside-desk
    cell: [17, 1]
    object: desk
  - name: behind-sofa
    cell: [24, 11]
    object: sofa
  - name: behind-boxes
    cell: [30, 2]
    object: boxes
  - name: plant-corner
    cell: [30, 30]
    object: plant

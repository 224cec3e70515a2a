name: medium-dense-room
description: >
  A 6.6 m by 6.6 m room (22 x 22 cells inside the walls) with fifteen pieces of household and
  office furniture spread across the whole map, zoned as a reading corner behind a free-standing
  bookshelf, a kitchen along the north wall, a dining table in the middle, a desk on the west
  wall, a TV corner with sofa and coffee table, and storage in the corners. Models the medium-
  dense-room environment of the paper. large-sparse-room holds the same objects with the same
  footprints. The hider starts in the north-west corner and the seeker on the east wall. Seven
  hiding spots, one hider strategy each.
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
  "C": {object: cabinet}
  "D": {object: desk}
  "A": {object: armchair}
  "V": {object: tv-stand}
  "K": {object: coffee-table}
  "U": {object: sofa}
  "X": {object: boxes}
  "P": {object: plant}
  "W": {object: bin}
  "I": {object: shelf}
  "R": {object: printer}
grid: |
  ########################
  #hhh...B.....NNNNNN..FF#
  #hhh...B.............FF#
  #hhh...B...............#
  #......B.......RR......#
  #......B.......RR......#
  #......B............CC.#
  #..........TTTT.....CC.#
  #..........TTTT........#
  #DD........TTTT........#
  #DD....................#
  #DD....VVVV.........sss#
  #DD.................sss#
  #......KKK..........sss#
  #......KKK.......I.....#
  #................I.....#
  #.....UUUUUU.AA..I.....#
  #.....UUUUUU.AA..I.....#
  #......................#
  #......................#
  #XXX................PP.#
  #XXX................PP.#
  #...........W..........#
  ########################
hiding_spots:
  - name: behind-bookshelf
    cell: [2, 8]
    object: bookshelf
  - name: beside-fridge
    cell: [1, 20]
    object: fridge
  - name: behind-cabinet
    cell: [7, 22]
    object: cabinet
  - name: beside-desk
    cell: [13, 1]
    object: desk
  - name: behind-sofa
    cell: [18, 8]
    object: sofa
  - name: behind-boxes
    cell: [22, 2]
    object: boxes
  - name: plant-corner
    cell: [22, 22]
    object: plant
